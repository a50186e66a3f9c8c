"""Exception hierarchy. Every error that bad input can cause derives from FxtexError; the CLI turns
these into a one-line message and exit status 2, never a traceback."""


class FxtexError(Exception):
    """Base class of all fxtex errors."""


class SceneError(FxtexError, ValueError):
    """Bad scene input: the message names the file (and line, where there is one)."""


class GLError(FxtexError, RuntimeError):
    """No usable OpenGL context, or a shader that does not compile (the message says which)."""


class OutputError(FxtexError, OSError):
    """The output folder cannot be written as asked (exists without --overwrite, ...)."""
