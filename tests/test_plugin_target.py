"""The plugin's compile target (lmpsed/plugin.py): built for the processor by default, the processor's signature
in the cache key, ``LMPSED_PLUGIN_ARCH`` and ``LMPSED_PLUGIN_CXXFLAGS`` honoured and checked."""
import pytest

from lmpsed import plugin


def test_native_is_the_default_and_generic_builds_without_march(monkeypatch):
    monkeypatch.delenv("LMPSED_PLUGIN_ARCH", raising=False)
    monkeypatch.delenv("LMPSED_PLUGIN_CXXFLAGS", raising=False)
    cmd = plugin.compile_command([plugin.source_dir() / "pair_mlj.cpp"], plugin.source_dir() / "x.o", [])
    assert "-march=native" in cmd and "-ffp-contract=off" in cmd     # this machine's compiler takes it
    assert "-fno-math-errno" in cmd
    assert "-mprefer-vector-width=128" in cmd                         # no wide vectors: they slowed the wheel's code
    monkeypatch.setenv("LMPSED_PLUGIN_ARCH", "generic")
    cmd = plugin.compile_command([plugin.source_dir() / "pair_mlj.cpp"], plugin.source_dir() / "x.o", [])
    assert not any(c.startswith("-march") for c in cmd) and "-ffp-contract=off" in cmd
    monkeypatch.setenv("LMPSED_PLUGIN_ARCH", "x86-64-v3")
    assert plugin.arch_flags() == ["-march=x86-64-v3"]


def test_the_cache_key_holds_target_and_processor(monkeypatch):
    monkeypatch.delenv("LMPSED_PLUGIN_CXXFLAGS", raising=False)
    monkeypatch.setenv("LMPSED_PLUGIN_ARCH", "native")
    native = plugin.plugin_path()
    monkeypatch.setattr(plugin, "cpu_signature", lambda: "vendor_id:OtherVendor\nflags:sse2")
    assert plugin.plugin_path() != native          # another kind of node: its own build
    monkeypatch.setenv("LMPSED_PLUGIN_ARCH", "generic")
    generic = plugin.plugin_path()
    monkeypatch.setattr(plugin, "cpu_signature", lambda: "anything else")
    assert plugin.plugin_path() == generic         # the generic build does not depend on the processor
    assert generic != native
    monkeypatch.setenv("LMPSED_PLUGIN_CXXFLAGS", "-ffp-contract=fast")
    assert plugin.plugin_path() != generic
    assert plugin.compile_command([], plugin.source_dir() / "x.o", [])[-3] == "-ffp-contract=fast"


def test_signature_names_the_instruction_set():
    sig = plugin.cpu_signature()
    assert sig and sig == plugin.cpu_signature()


@pytest.mark.parametrize("bad", ["x86-64; rm -rf /", "a b", "$(x)"])
def test_a_bad_target_is_refused_naming_the_variable(monkeypatch, bad):
    monkeypatch.setenv("LMPSED_PLUGIN_ARCH", bad)
    with pytest.raises(ValueError, match="LMPSED_PLUGIN_ARCH"):
        plugin.plugin_path()
