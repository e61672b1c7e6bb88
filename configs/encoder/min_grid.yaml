# The nearest return of each cell of a rows x cols grid over the depth image (pafl.vision.autoencoder.MinGrid):
# z = rows * cols fractions of the camera's range, no weights, nothing to train (docs/vision.md).
name: min_grid
rows: 6                      # the grid; each must divide the camera's height / width (48 x 64 -> 8 x 8 pixel cells)
cols: 8
train: {}                    # nothing to fit: the pipeline's autoencoder step only measures the reconstruction
