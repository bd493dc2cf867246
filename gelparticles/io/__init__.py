"""Result files: H5MD 1.1 writer/reader with atomic writes."""
from .h5md import (FORMAT_VERSION, ResultFile, ResultFileError, ResultWriter, is_complete_result,
                   read_result)

__all__ = ["FORMAT_VERSION", "ResultFile", "ResultFileError", "ResultWriter", "read_result",
           "is_complete_result"]
