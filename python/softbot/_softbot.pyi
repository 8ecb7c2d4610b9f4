"""Type stubs of the native module (JSON text in and out; see softbot/__init__.py)."""

from typing import List, Optional

__version__: str

class SpecError(ValueError):
    """The spec, a param or a target is invalid; str(e) is the rendered diagnostic."""

class FeaError(RuntimeError):
    """The FEA could not run (gmsh or ccx missing or failing); str(e) says why."""

class BuildError(SpecError):
    """The solved design's solid cannot be built; str(e) is the rendered diagnostic."""

def check(path: str, defines: List[str]) -> str: ...
def compile(
    path: str, job: str, out: Optional[str] = None, fea_level: Optional[int] = None, fea_cores: int = 0
) -> str: ...
def batch(path: str, jobs: List[str], threads: int = 0, timings: bool = False) -> List[str]: ...
