"""The package's one-line user errors that several layers raise (kept free of heavy imports, so the
command line can catch them before it loads the solver)."""


class ResultFileError(Exception):
    """A file is not a readable gelparticles result; the message is one line."""
