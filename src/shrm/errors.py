"""Exceptions raised by shrm."""


class ShrmError(ValueError):
    """Bad input or a problem shrm cannot solve; the message says which and where."""


class NoRealModeError(ShrmError):
    """The leg lengths of a module admit no real assembly mode."""


class SingularityError(ShrmError):
    """A singular configuration was met where a regular one is needed."""


class MissingExtraError(ImportError):
    """An optional engine or plotting package is not installed."""

    def __init__(self, package, extra):
        super().__init__(f"{package} is not installed; install it with: pip install 'shrm[{extra}]'")
        self.package = package
        self.extra = extra
