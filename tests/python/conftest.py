"""Shared fixtures: where the packaged FMUs are (built by `cargo xtask fmus`)."""
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"


def fmu_paths():
    return sorted(FMU_DIR.glob("*.fmu"))


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def fmu_dir():
    if not any(FMU_DIR.glob("*.fmu")):
        pytest.fail("no FMUs in target/fmu: run `cargo xtask fmus` first")
    return FMU_DIR


@pytest.fixture(scope="session")
def es_fmu(fmu_dir):
    return str(fmu_dir / "ExtremumSeeking.fmu")
