"""Training precision: bf16 autocast only where the CPU computes bf16 in hardware."""

from trolleybot.perception.umcp.precision import cpu_flags, native_bf16, resolve_bf16

AVX2_ONLY = "processor\t: 0\nmodel name\t: Intel(R) Xeon(R) Processor\nflags\t\t: fpu sse2 avx avx2 fma\n\nprocessor\t: 1\nflags\t\t: fpu sse2 avx avx2 fma\n"
SAPPHIRE = "processor\t: 0\nflags\t\t: fpu avx2 avx512f avx512_bf16 amx_bf16 amx_tile\n"
ARM = "processor\t: 0\nFeatures\t: fp asimd bf16 i8mm\n"


def test_flags_are_read_from_cpuinfo_and_a_missing_file_has_none(tmp_path):
    (tmp_path / "avx2").write_text(AVX2_ONLY)
    (tmp_path / "arm").write_text(ARM)
    assert cpu_flags(tmp_path / "avx2") == {"fpu", "sse2", "avx", "avx2", "fma"}
    assert "asimd" in cpu_flags(tmp_path / "arm")
    assert cpu_flags(tmp_path / "absent") == set()


def test_bf16_is_native_only_with_avx512_bf16_or_amx(tmp_path):
    (tmp_path / "avx2").write_text(AVX2_ONLY)
    (tmp_path / "spr").write_text(SAPPHIRE)
    assert not native_bf16(cpu_flags(tmp_path / "avx2"))
    assert native_bf16(cpu_flags(tmp_path / "spr"))
    assert native_bf16({"avx512f", "avx512_bf16"}) and not native_bf16({"avx512f"})
    assert not native_bf16(set())


def test_an_explicit_setting_wins_and_auto_follows_this_cpu():
    assert resolve_bf16(True) is True and resolve_bf16(False) is False
    assert resolve_bf16(None) is native_bf16()


def test_bench_train_times_both_precisions_and_says_what_auto_picks(tmp_path):
    import json

    import pytest

    pytest.importorskip("torch")
    from trolleybot.cli import main

    assert main(["bench", "train", "--out", str(tmp_path), "--input", "128x96", "--batch", "2", "--steps", "2"]) == 0
    report = json.loads((tmp_path / "train.json").read_text())
    assert report["auto_picks"] == ("bf16" if native_bf16() else "fp32")
    for name in ("fp32", "bf16"):
        r = report["results"][name]
        assert len(r["step_s"]) == 2 and r["step_s_median"] == r["step_s"][1] and r["images_per_s"] > 0
    assert report["machine"]["cpu_count"] and report["versions"]["torch"] != "missing"
    assert main(["bench", "train", "--out", str(tmp_path), "--steps", "1"]) == 2  # the only step would be the warm-up
