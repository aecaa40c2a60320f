"""pytest hooks for bench/test_bench_python.py: a per-call percentile table at the end of the run."""

import pytest

_REPORT = pytest.StashKey[list]()


def pytest_configure(config):
    config.stash[_REPORT] = []


@pytest.fixture
def per_call_report(request):
    """List of (entry, figures) that the benchmarks fill; printed by pytest_terminal_summary."""
    return request.config.stash[_REPORT]


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    rows = config.stash.get(_REPORT, [])
    if not rows:
        return
    tr = terminalreporter
    tr.section("natmotion per-call latency (single calls, us)")
    tr.write_line(f"{'name':<48}{'p50':>10}{'p99':>10}{'p99.9':>10}{'max':>10}{'calls':>8}")
    for entry, f in rows:
        tr.write_line(
            f"{entry:<48}{f['p50_us']:10.3f}{f['p99_us']:10.3f}{f['p999_us']:10.3f}{f['max_us']:10.3f}{f['calls']:8d}"
        )
