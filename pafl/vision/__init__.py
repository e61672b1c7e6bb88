"""Vision student: depth frames, autoencoder (``ENCODERS``), student policy, distillers (``DISTILLERS``),
the end-to-end pipeline and latency measurement. See ``docs/vision.md``."""

from pafl.vision import autoencoder, distill, recurrent  # noqa: F401  (register the entries; recurrent: "gru")
