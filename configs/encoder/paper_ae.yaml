# The paper's autoencoder: 3 stride-2 conv layers -> flatten -> linear -> z; decoder a 3-layer MLP; L2 loss.
# Image size comes from the camera (sensor.camera); inputs are clip(depth / max_range, 0, 1).
name: paper_ae
latent_dim: 64               # size of the embedding z the student sees
channels: [16, 32, 32]       # conv output channels (each layer halves the image; ReLU)
kernels: [5, 3, 3]           # conv kernel sizes
decoder_hidden: [256, 512]   # the decoder MLP's two hidden layers (output layer: H*W, sigmoid)
train:
  epochs: 8                  # passes over the teacher-flown frames
  batch_size: 256
  lr: 1.0e-3
  val_fraction: 0.1          # held-out tail of the records (later in time than every training frame)
