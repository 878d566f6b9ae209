"""trolleybot: an autonomy stack for robots that collect luggage trolleys at airports.

Areas import as ``trolleybot.<area>``: perception, planning, control, behaviour, sim.
"""

import sys
from pathlib import Path

__version__ = "0.1.0"


def _installed_copy_first() -> None:
    """Started from the repository root, Python finds this source folder before an installed
    trolleybot, and the source folder alone lacks the areas (``pyproject.toml`` maps them in from
    the top-level folders). When a plain install is on the path, its copy goes first on this
    package's path, so every module imports from the install, as from any other directory. An
    editable install maps the areas itself and is left alone."""
    here = Path(__file__).resolve().parent
    if (here / "sim").is_dir():
        return  # an installed copy: it holds the areas
    for entry in sys.path:
        candidate = (Path(entry) if entry else Path.cwd()).resolve() / "trolleybot"
        if candidate != here and (candidate / "sim" / "__init__.py").is_file():
            __path__.insert(0, str(candidate))
            return


_installed_copy_first()
