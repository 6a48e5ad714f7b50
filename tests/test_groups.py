"""The worker groups of the README's test command (``-n auto --dist loadgroup``)."""


def test_the_tests_reading_the_smoke_run_share_one_group_the_rest_group_by_module(request):
    """tests/conftest.py: one group for every test that needs the smoke run (it is made
    once, on that group's worker), one per module for the others (a module fixture is
    built once). Checked over every test of this session."""
    items = request.session.items
    assert request.node in items
    for item in items:
        mark = item.get_closest_marker("xdist_group")
        assert mark is not None, f"{item.nodeid}: no worker group"
        module = item.nodeid.split("::")[0].split("@")[0]
        want = "smoke_workflow" if "smoke_workflow" in item.fixturenames else module
        assert mark.args[0] == want, item.nodeid
