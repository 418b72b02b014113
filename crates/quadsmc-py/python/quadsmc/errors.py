"""The exceptions quadsmc raises."""


class QuadsmcError(Exception):
    """Base of every quadsmc error."""


class ScenarioError(QuadsmcError, ValueError):
    """A scenario (name, file or dict) that cannot be used; the message names the field and the value."""


class InputError(QuadsmcError, ValueError):
    """An argument of the wrong shape, a NaN where none is allowed, or an
    unknown name; the message names the argument (``state``,
    ``params.mass``) and what it must be."""


class InputTypeError(InputError, TypeError):
    """An argument that cannot be read as the type asked for (text where
    numbers go, an object that does not convert to an array); a
    ``TypeError`` as well as an ``InputError``."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during ``quadsmc.montecarlo``: a ``KeyboardInterrupt`` (so
    ``except KeyboardInterrupt`` catches it) whose ``result`` holds the runs
    that finished, as ``montecarlo`` returns them, with
    ``result["summary"]["interrupted"]`` true."""

    def __init__(self, message: str, result: dict):
        super().__init__(message)
        self.result = result
