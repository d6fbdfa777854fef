"""rtdenoise: real-time ray-tracing denoisers and a neural upscaler in PyTorch.

The shared core lives here: the channel registry, the frame type passed between stages, EXR I/O, the v1
frame-sequence format, camera and resampling, metrics, validation and the config loader. It imports no stage.
Stages import as ``rtdenoise.data_gen``, ``rtdenoise.denoise``, ``rtdenoise.models``, ``rtdenoise.training`` and
``rtdenoise.export``; the command line and the bench are the front-end, ``rtdenoise.app``.
"""

__version__ = "0.1.0"
