import pytest


@pytest.fixture(scope="session")
def gl():
    """The process's one headless GL context (EGL, else OSMesa)."""
    from fxtex.gl import GLContext

    return GLContext.shared()


@pytest.fixture
def gl_clean(gl):
    """The context, checked to carry no pending GL error before and after the test."""
    assert gl.ctx.error == "GL_NO_ERROR"
    yield gl
    assert gl.ctx.error == "GL_NO_ERROR"
