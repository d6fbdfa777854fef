"""Errors raised at the edges (files, configs, CLI). Each names the file/channel/key and what was expected."""

from __future__ import annotations


class FormatError(ValueError):
    """Base class: a sequence folder or EXR file does not follow format v1 (docs/FORMAT.md)."""


class UnknownVersionError(FormatError):
    """sequence.json has another `format` or `version` than this code reads."""


class MetadataError(FormatError):
    """sequence.json is missing a key, has a wrong type or inconsistent values."""


class MissingFrameError(FormatError):
    """A frame file listed by sequence.json (frames) is not on disk."""


class MissingChannelError(FormatError):
    """An EXR file lacks a channel that was asked for or that sequence.json lists."""


class ChannelSizeError(FormatError):
    """A channel has another resolution than sequence.json states."""


class ChannelDTypeError(FormatError):
    """A channel is stored in a pixel type other than half or float."""


class TruncatedFileError(FormatError):
    """An EXR file cannot be decoded (cut short, corrupt, not EXR)."""


class NonFiniteError(FormatError):
    """A G-buffer channel holds NaN or Inf (colour may hold them; G-buffers may not)."""


class ConfigError(ValueError):
    """A YAML config or params file has an unknown/mistyped key or a bad value."""


class OutputExistsError(ValueError):
    """An output folder or file already holds a result (another run's frames, a finished model); the message says
    what is there and which flag replaces it (``--overwrite``) or continues it (``--resume``)."""


class NothingToResumeError(ValueError):
    """``--resume`` was given but the run folder has no checkpoint to continue from (a mistyped ``--out``?)."""


class TrainingCollapsed(RuntimeError):
    """Training stopped: the gradient stayed exactly zero for ``optim.stall_steps`` steps (a collapsed network)."""


# what the CLI reports as one line (exit 1) without a traceback: bad input or a refused write, the user's to fix
USER_ERRORS = (FormatError, ConfigError, FileNotFoundError, OutputExistsError, NothingToResumeError, TrainingCollapsed)
