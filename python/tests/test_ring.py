"""bikesim.Ring against a live bikesimd (virtual rig) while it writes: every sample whole (no torn samples), cycles
consecutive, losses counted; and the same checks as bikesimctl (magic, version, geometry, schema, heartbeat,
generation) with clear errors."""

import os
import shutil
import subprocess
import time
import uuid

import numpy as np
import pytest

import bikesim
from bikesim import ring as ring_module


def start_daemon(bikesimd_bin, tmp_path, duration_s):
    """bikesimd on the virtual rig writing a fresh ring in /dev/shm: (ring path, process, its open log file)."""
    ring_path = f"/dev/shm/bikesim-py-{uuid.uuid4().hex[:10]}"
    config = tmp_path / "daemon.toml"
    config.write_text(f'[loop]\nrequire_rt = false\n[ipc]\nring_path = "{ring_path}"\n'
                      f'control_socket = "{tmp_path}/control.sock"\n[dds]\nenabled = false\n')
    log = open(tmp_path / "daemon.log", "w")
    p = subprocess.Popen([bikesimd_bin, "--config", str(config), "--duration", str(duration_s)], stdout=log,
                         stderr=log)
    return ring_path, p, log


@pytest.fixture
def daemon(bikesimd_bin, tmp_path):
    ring_path, p, log = start_daemon(bikesimd_bin, tmp_path, 30)
    # Until the loop publishes (after the ring appears, the Kalman priming runs first; slow on a loaded machine).
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if os.path.exists(ring_path) and os.path.getsize(ring_path) > 12288:
            with open(ring_path, "rb") as f:
                f.seek(128)
                if int.from_bytes(f.read(8), "little") > 10:
                    break
        time.sleep(0.02)
    yield ring_path
    p.terminate()
    p.wait(10)
    log.close()
    if os.path.exists(ring_path):
        os.unlink(ring_path)


def test_ring_reads_a_live_daemon_without_torn_samples(daemon):
    with bikesim.Ring(daemon) as r:
        assert r.period_ns == 1_000_000
        samples = []
        end = time.monotonic() + 2.0
        while time.monotonic() < end or not samples:
            batch = r.read_new()
            if len(batch):
                samples.append(batch)
            time.sleep(0.002)
        s = np.concatenate(samples)
        assert len(s) > 500
        cycles = s["cycle"].astype(np.int64)
        # Consecutive unless counted as lost.
        assert int(np.sum(np.diff(cycles) - 1)) == r.lost
        assert r.lost == 0
        # A torn sample would mix words of two cycles: t_s must be exactly the cycle's time, every word plausible.
        expected_t = cycles.astype(np.float64) * 1_000_000 / 1e9
        assert np.array_equal(s["t_s"], expected_t)
        assert set(np.unique(s["state"])) <= set(bikesim.STATE_CODES)
        assert np.all(np.isfinite(s["phi_rad"]))
        latest = r.latest()
        assert latest["cycle"] >= cycles[-1]
        r.check()


def test_ring_checks_like_bikesimctl(daemon, tmp_path):
    with pytest.raises(bikesim.RingError, match="no state ring"):
        bikesim.Ring(str(tmp_path / "none"))
    bad = tmp_path / "bad"
    bad.write_bytes(b"\0" * 20000)
    with pytest.raises(bikesim.RingError, match="not a bikesim state ring"):
        bikesim.Ring(str(bad))
    short = tmp_path / "short"
    short.write_bytes(b"BKSIMRNG")
    with pytest.raises(bikesim.RingError, match="smaller than the 12288-byte ring header"):
        bikesim.Ring(str(short))
    # A copy of the live ring: the same header, then altered word by word.
    live = open(daemon, "rb").read()

    def altered(word, value, size=None):
        data = bytearray(live if size is None else live[:size])
        data[word * 8:word * 8 + 8] = int(value).to_bytes(8, "little")
        path = tmp_path / f"ring-{uuid.uuid4().hex[:6]}"
        path.write_bytes(bytes(data))
        return str(path)

    with pytest.raises(bikesim.RingError, match="ABI version 2"):
        bikesim.Ring(altered(1, 2))
    with pytest.raises(bikesim.RingError, match="bad ring geometry"):
        bikesim.Ring(altered(5, 1000))
    with pytest.raises(bikesim.RingError, match="truncated"):
        bikesim.Ring(altered(0, int.from_bytes(b"BKSIMRNG", "little"), size=20000))
    with pytest.raises(bikesim.RingError, match="schema differs"):
        bikesim.Ring(altered(7, 12345))
    # A copy is not written any more: its heartbeat goes stale.
    copy = altered(0, int.from_bytes(b"BKSIMRNG", "little"))
    time.sleep(0.3)
    with pytest.raises(bikesim.RingError, match="stale heartbeat"):
        bikesim.Ring(copy, max_heartbeat_age_s=0.2)
    assert ring_module.schema_hash() == int.from_bytes(live[56:64], "little")


def test_ring_generation_change_is_an_error(daemon, tmp_path):
    copy = tmp_path / "ring-copy"
    shutil.copyfile(daemon, copy)
    r = bikesim.Ring(str(copy), max_heartbeat_age_s=None)
    with open(copy, "r+b") as f:  # a "restart": another generation on the same path
        f.seek(80)
        f.write((r.generation + 1).to_bytes(8, "little"))
    with pytest.raises(bikesim.RingError, match="the daemon restarted"):
        r.check()
    r.close()


def _fake_ring(live, tmp_path, writer_pid):
    """A squatter's fake: the live ring's bytes, claimed by writer_pid (start time unknown), heartbeat now."""
    data = bytearray(live)
    for word, value in ((8, writer_pid), (9, 0), (26, 0), (24, time.monotonic_ns())):
        data[word * 8:word * 8 + 8] = int(value).to_bytes(8, "little")
    path = f"/dev/shm/bikesim-py-fake-{uuid.uuid4().hex[:10]}"
    with open(path, "wb") as f:
        f.write(bytes(data))
    return path


@pytest.mark.skipif(os.geteuid() != 0, reason="chown to another user needs root")
def test_ring_refuses_a_file_of_another_user(daemon, tmp_path):
    # docs/design.md §13: nobody (uid 65534) put a plausible ring with writer pid 1 (alive) at the path.
    fake = _fake_ring(open(daemon, "rb").read(), tmp_path, 1)
    try:
        bikesim.Ring(fake).close()  # our own file: trusted, pid 1 alive, heartbeat fresh
        os.chown(fake, 65534, 65534)
        with pytest.raises(bikesim.RingError, match="owned by uid 65534"):
            bikesim.Ring(fake)
    finally:
        os.unlink(fake)


def test_ring_says_not_running_right_after_kill_9(bikesimd_bin, tmp_path):
    ring_path, p, log = start_daemon(bikesimd_bin, tmp_path, 60)
    try:
        deadline = time.monotonic() + 30
        ring = None
        while ring is None and time.monotonic() < deadline:
            try:
                ring = bikesim.Ring(ring_path)
            except bikesim.RingError:
                time.sleep(0.05)
        assert ring is not None, open(tmp_path / "daemon.log").read()
        ring.check()
        p.kill()
        p.wait(10)
        # Its heartbeat is still fresh; its pid is gone.
        with pytest.raises(bikesim.RingError, match=f"writer pid {p.pid} is gone"):
            ring.check()
        with pytest.raises(bikesim.RingError, match=f"writer pid {p.pid} is gone"):
            bikesim.Ring(ring_path)
        ring.close()
    finally:
        if p.poll() is None:
            p.kill()
            p.wait(10)
        log.close()
        if os.path.exists(ring_path):
            os.unlink(ring_path)
