"""Importing GTPyhop domain modules unchanged: ``import gtpyhop`` resolves to rhtn.gtpyhop."""

from __future__ import annotations

import sys
import textwrap

import rhtn.gtpyhop as gtpyhop

DOMAIN_FILE = textwrap.dedent("""
    import gtpyhop

    the_domain = gtpyhop.Domain(__name__)

    def hop(state, who):
        state.hops[who] += 1
        return state

    gtpyhop.declare_actions(hop)
    gtpyhop.declare_task_methods('hop_twice', lambda s, who: [('hop', who), ('hop', who)])
    planner = gtpyhop
""")


def test_a_domain_file_saying_import_gtpyhop_plans_with_rhtn(tmp_path, monkeypatch):
    (tmp_path / "hopping_domain.py").write_text(DOMAIN_FILE)
    monkeypatch.syspath_prepend(str(tmp_path))
    module = gtpyhop.import_unchanged("hopping_domain")
    assert module.planner is gtpyhop
    assert isinstance(module.the_domain, gtpyhop.Domain)
    state = gtpyhop.State("s", hops={"kim": 0})
    plan = gtpyhop.find_plan(state, [("hop_twice", "kim")], domain=module.the_domain)
    assert plan == [("hop", "kim"), ("hop", "kim")]


def test_the_alias_puts_sys_modules_and_sys_path_back():
    before_modules = {k: v for k, v in sys.modules.items() if k.split(".")[0] == "gtpyhop"}
    before_path = list(sys.path)
    with gtpyhop.gtpyhop_alias() as alias:
        import gtpyhop as inside

        assert inside is alias is gtpyhop
        sys.path.append("../")  # what GTPyhop's example packages do on import
    after = {k: v for k, v in sys.modules.items() if k.split(".")[0] == "gtpyhop"}
    assert after == before_modules and sys.path == before_path


def test_gtpyhops_example_modules_load_with_the_installed_test_harness():
    module = gtpyhop.import_unchanged("gtpyhop.examples.backtracking_htn")
    assert module.gtpyhop is gtpyhop
    assert callable(module.th.check_result)
    assert not hasattr(gtpyhop, "examples") and not hasattr(gtpyhop, "test_harness")
    assert "gtpyhop.examples.backtracking_htn" not in sys.modules or (
        sys.modules["gtpyhop.examples.backtracking_htn"] is not module)


def test_an_alias_inside_an_alias_changes_nothing():
    with gtpyhop.gtpyhop_alias() as outer, gtpyhop.gtpyhop_alias() as inner:
        assert outer is inner is sys.modules["gtpyhop"]
    assert sys.modules.get("gtpyhop") is not gtpyhop
