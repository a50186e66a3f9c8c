"""The only package that imports moderngl: the context owner and the shader program loader."""
from .context import GLContext
from .programs import shader_source

__all__ = ["GLContext", "shader_source"]
