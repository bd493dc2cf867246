"""Records the source commit in the installed package (gelparticles/_commit.py), so a result made
by an installed copy names the code that made it: 'unknown' when built from a tree without git."""
import subprocess
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


def source_commit(here: Path) -> str:
    try:
        sha = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10)
        if sha.returncode != 0:
            return "unknown"
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no", "--",
                                "gelparticles", "kernels"], capture_output=True, text=True, timeout=10)
        return sha.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


class BuildWithCommit(build_py):
    def run(self):
        super().run()
        target = Path(self.build_lib) / "gelparticles" / "_commit.py"
        target.write_text('"""Written at build time by setup.py."""\n'
                          f'COMMIT = "{source_commit(Path(__file__).resolve().parent)}"\n')


setup(cmdclass={"build_py": BuildWithCommit})
