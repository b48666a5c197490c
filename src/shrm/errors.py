"""Exceptions raised by shrm."""


class ShrmError(ValueError):
    """Bad input or a problem shrm cannot solve; the message says which and where."""


class NoRealModeError(ShrmError):
    """The leg lengths of a module admit no real assembly mode."""


class SingularityError(ShrmError):
    """A singular configuration was met where a regular one is needed.

    ``fraction`` (0..1, where along a path), ``sigma_min`` (smallest singular value met) and
    ``index`` (which member of a batch, 0-based) are set when known, else None.
    """

    def __init__(self, message, fraction=None, sigma_min=None, index=None):
        super().__init__(message)
        self.fraction = fraction
        self.sigma_min = sigma_min
        self.index = index


class MissingExtraError(ImportError):
    """An optional engine or plotting package is not installed."""

    def __init__(self, package, extra):
        super().__init__(f"{package} is not installed; install it with: pip install 'shrm[{extra}]'")
        self.package = package
        self.extra = extra
