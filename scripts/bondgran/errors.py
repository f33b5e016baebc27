"""Every error bondgran raises for a user to read: each names the file, the key or the value at
fault and, where there is one, the way forward. The command line prints them as one line
(__main__); a library caller catches them by type."""


class SceneError(ValueError):
    """A scene parameter is unknown, malformed or unphysical."""


class EngineMissing(RuntimeError):
    """The styles are not built, or the lammps Python module is not importable."""


class PackFormatError(ValueError):
    """A pack file is malformed or unusable; the message names the file and line."""


class OutputError(RuntimeError):
    """A run's output is incomplete or cannot be continued."""


class OutputFolderError(OSError):
    """An output folder that cannot be made or written into."""


class AnalysisError(ValueError):
    """The run cannot give what was asked, e.g. a fit range outside its strain."""
