"""What made a suite's results: the code, the configs, the model and the scenario itself.

Each ``result.json`` carries a provenance; a resume compares it with the running one and refuses
results made by other code, other configs or another model, so a report never mixes runs of two
versions of the product without saying so (``--fresh`` discards them).

The code and config hashes are over the files themselves (the package's ``.py`` files and the
shipped YAML), so an uncommitted edit counts; the commit is recorded beside them for readers.
"""

from __future__ import annotations

import dataclasses
import hashlib
import subprocess
from dataclasses import dataclass
from pathlib import Path

import trolleybot
from trolleybot.sim.twin.realism import MISSION_REALISM

KEYS = ("code_sha256", "config_sha256", "model_sha256", "realism")  # what must match for a resume


class ProvenanceMismatch(ValueError):
    """Results in the output folder were made by other code, configs or model."""


class WorkerMismatch(ValueError):
    """A worker runs other code or configs than the command that sent it a scenario."""


def _tree_hash(root: Path, pattern: str) -> str:
    h = hashlib.sha256()
    for p in sorted(root.rglob(pattern)):
        if "__pycache__" in p.parts:
            continue
        h.update(str(p.relative_to(root)).encode())
        h.update(b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def _commit(root: Path) -> str | None:
    """The checkout's commit (with ``+dirty`` for uncommitted changes), or None outside git."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root, capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("+dirty" if dirty else "")


@dataclass(frozen=True)
class Provenance:
    """The code, configs and model of a run (sha256 hex digests), and the commit if known."""

    code_sha256: str
    config_sha256: str
    model_sha256: str
    commit: str | None
    version: str
    realism: str = "ideal"  # the twin's profile

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def code_digests() -> tuple[str, str]:
    """sha256 of this installation's code (``*.py`` of the package and the areas a mission runs)
    and of its shipped configs (``*.yaml``): what a worker compares with its command's."""
    from importlib import resources

    package = Path(trolleybot.__file__).resolve().parent
    areas = [Path(str(resources.files(f"trolleybot.{a}"))) for a in ("perception", "planning", "control", "behaviour", "sim")]
    code = hashlib.sha256("".join(_tree_hash(p, "*.py") for p in [package, *areas]).encode()).hexdigest()
    return code, config_digest()


def config_digest() -> str:
    """sha256 of the shipped configs (``*.yaml``) as they are on disk now."""
    from importlib import resources

    return _tree_hash(Path(str(resources.files("trolleybot.config_files"))), "*.yaml")


def current(model: Path | None = None, realism: str = MISSION_REALISM) -> Provenance:
    """The provenance of a run started now with ``model`` (default: the shipped one) in a twin of
    the ``realism`` profile."""
    from importlib import metadata

    from trolleybot.perception.detector import default_model
    from trolleybot.perception.model_card import file_sha256

    package = Path(trolleybot.__file__).resolve().parent
    code, config = code_digests()
    try:
        version = metadata.version("trolleybot")
    except metadata.PackageNotFoundError:
        version = "unknown"
    return Provenance(code, config, file_sha256(Path(model) if model else default_model()), _commit(package.parent), version, realism)


def scenario_hash(scenario) -> str:
    """A digest of a scenario's own definition (its scene, seed, faults, limits)."""
    return hashlib.sha256(repr(scenario).encode()).hexdigest()


def check_resume(path: Path, result: dict, now: Provenance, scenario_sha256: str) -> None:
    """Raise ``ProvenanceMismatch`` unless ``result`` (read from ``path``) was made by the same
    code, configs, model and scenario definition as a run started now."""
    then = result.get("provenance")
    if not isinstance(then, dict):
        raise ProvenanceMismatch(f"{path} records no provenance (made before results carried one): run with --fresh to discard the earlier results, or choose another --out")
    diff = [k for k in KEYS if then.get(k) != getattr(now, k)]
    if result.get("scenario_sha256") != scenario_sha256:
        diff.append("scenario definition")
    if diff:
        what = ", ".join(k.replace("_sha256", "") + (" profile" if k == "realism" else "") for k in diff)
        raise ProvenanceMismatch(
            f"{path} was made by other {what} (its commit {then.get('commit') or 'unknown'}, now {now.commit or 'unknown'}): run with --fresh to discard the earlier results, or choose another --out"
        )
