"""Reading bikesimd's live state ring (ABI v1, docs/design.md §7) from Python with numpy, read-only.

The checks are those of bikesimctl: the file's owner (docs/design.md §13: root, the user bikesim, the reader's own
user, or the owner of a private directory holding it; anything else may be a squatter's fake), magic, major version,
header geometry against the file size, the CycleRecord schema hash, the writer's process (pid and start time: a
killed daemon's heartbeat still looks fresh), a fresh heartbeat, and the generation (a daemon restart is an error,
never spliced into one stream).
Every sample is read with the seqlock protocol: slot sequence 2k+2 before and after the copy, else it is retried
(torn) or counted as lost (lapped: the writer overwrote it first).
"""

import mmap
import os
import pwd
import stat
import time

import numpy as np

from .io import COLUMNS

MAGIC = b"BKSIMRNG"
VERSION_MAJOR = 1
HEADER_SIZE_V1 = 12288
SLOT_SIZE_V1 = 256

# Word offsets in the header (ipc/include/bikesim/ipc/ring_layout.hpp).
_W_MAGIC, _W_MAJOR, _W_MINOR, _W_HEADER, _W_SLOT, _W_COUNT, _W_PAYLOAD, _W_SCHEMA = range(8)
_W_PID, _W_START_TICKS, _W_GENERATION, _W_CREATED, _W_PERIOD = range(8, 13)
DAEMON_USER = "bikesim"  # the installed service's User= (ipc/include/bikesim/ipc/ring_owner.hpp)
DEFAULT_RING = "/run/bikesim/state"  # bikesimd's default ipc.ring_path (docs/design.md §16)
_W_HEAD = 128 // 8
_W_HEARTBEAT = 192 // 8
_W_CLOSED = 208 // 8

DTYPE = np.dtype([(name, "<u8" if t == "std::uint64_t" else "<f8") for name, t in COLUMNS])


def _fnv1a64(text, h=0xCBF29CE484222325):
    for byte in text.encode():
        h ^= byte
        h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def schema_hash():
    """The hash of the CycleRecord field list, computed as the C++ side does (ring_layout.hpp)."""
    h = _fnv1a64("bikesim.CycleRecord;")
    for name, t in COLUMNS:
        h = _fnv1a64(f"{t} {name} {name};", h)
    return h


class RingError(RuntimeError):
    """The ring cannot be read: missing, not a ring, another ABI, stale, or the daemon restarted."""


def _describe_uid(uid):
    try:
        return f"uid {uid} ({pwd.getpwuid(uid).pw_name})"
    except KeyError:
        return f"uid {uid}"


def untrusted_owner(path, owner):
    """None if `owner` may own the ring at `path`, else why not (the rule of ring_owner.hpp, word for word)."""
    if owner in (0, os.geteuid()):
        return None
    try:
        daemon_uid = pwd.getpwnam(DAEMON_USER).pw_uid
    except KeyError:
        daemon_uid = None
    if owner == daemon_uid:
        return None
    directory = os.path.dirname(path) or "."
    try:
        st = os.lstat(directory)
        private = stat.S_ISDIR(st.st_mode) and not st.st_mode & (stat.S_IWGRP | stat.S_IWOTH)
    except OSError:
        private = False
    if private and st.st_uid == owner:
        return None
    return (f"state ring {path} is owned by {_describe_uid(owner)}, which is not the daemon's user (trusted owners: "
            f"root, the user {DAEMON_USER}{'' if daemon_uid is not None else ' (none on this host)'}, the user of "
            f"this reader{', ' + _describe_uid(st.st_uid) + ' who owns ' + directory if private else ''}): refusing "
            f"to trust it; anyone who can write to {directory} may have put it there")


def process_alive(pid, start_ticks):
    """True if pid exists, is not a zombie and (when start_ticks is known) started at start_ticks (pid reuse)."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return True  # no /proc: trust kill()
    if fields[0] in ("Z", "X"):
        return False
    return start_ticks == 0 or int(fields[19]) == start_ticks


class Ring:
    """A read-only view of the state ring at `path` (default: $BIKESIM_RING or /run/bikesim/state)."""

    def __init__(self, path=None, max_heartbeat_age_s=2.0, from_oldest=False):
        self.path = path or os.environ.get("BIKESIM_RING", DEFAULT_RING)
        try:
            fd = os.open(self.path, os.O_RDONLY | os.O_CLOEXEC | os.O_NOFOLLOW)
        except FileNotFoundError:
            raise RingError(f"{self.path}: no state ring (is bikesimd running?)") from None
        except OSError as e:
            raise RingError(f"{self.path}: cannot open the state ring: {e.strerror}") from None
        try:
            st = os.fstat(fd)
            why = untrusted_owner(self.path, st.st_uid)
            if why:
                raise RingError(why)
            size = st.st_size
            if size < HEADER_SIZE_V1:
                raise RingError(f"{self.path}: {size} bytes, smaller than the {HEADER_SIZE_V1}-byte ring header")
            self._map = mmap.mmap(fd, size, prot=mmap.PROT_READ)
        finally:
            os.close(fd)
        self._h = np.frombuffer(self._map, dtype="<u8", count=HEADER_SIZE_V1 // 8)
        self._check_header(size)
        self.generation = int(self._h[_W_GENERATION])
        self._check_heartbeat(max_heartbeat_age_s)
        self.max_heartbeat_age_s = max_heartbeat_age_s
        self.slot_count = int(self._h[_W_COUNT])
        self.period_ns = int(self._h[_W_PERIOD])
        self._slots = np.frombuffer(self._map, dtype="<u8", offset=int(self._h[_W_HEADER]),
                                    count=self.slot_count * SLOT_SIZE_V1 // 8).reshape(self.slot_count,
                                                                                      SLOT_SIZE_V1 // 8)
        head = self.head
        self.cursor = max(0, head - self.slot_count + 1) if from_oldest else head
        self.lost = 0
        self.torn_retries = 0

    def _check_header(self, size):
        h = self._h
        if self._map[:8] != MAGIC:
            raise RingError(f"{self.path}: not a bikesim state ring (magic {self._map[:8]!r}, expected {MAGIC!r})")
        if int(h[_W_MAJOR]) != VERSION_MAJOR:
            raise RingError(f"{self.path}: ring ABI version {int(h[_W_MAJOR])}.{int(h[_W_MINOR])}; this reader "
                            f"understands version {VERSION_MAJOR}.x")
        header, slot, count = int(h[_W_HEADER]), int(h[_W_SLOT]), int(h[_W_COUNT])
        if header != HEADER_SIZE_V1 or slot != SLOT_SIZE_V1 or count == 0 or count & (count - 1):
            raise RingError(f"{self.path}: bad ring geometry (header {header} B, slot {slot} B, {count} slots; "
                            f"ABI v1 has a {HEADER_SIZE_V1} B header, {SLOT_SIZE_V1} B slots, a power-of-two count)")
        if size < header + slot * count:
            raise RingError(f"{self.path}: truncated: {size} bytes, the header declares {header + slot * count}")
        if int(h[_W_PAYLOAD]) != len(COLUMNS) or int(h[_W_SCHEMA]) != schema_hash():
            raise RingError(f"{self.path}: the sample schema differs (hash {int(h[_W_SCHEMA]):#x}, {int(h[_W_PAYLOAD])}"
                            f" words; this reader expects {schema_hash():#x}, {len(COLUMNS)} words): update bikesim")

    def _check_heartbeat(self, max_age_s):
        if int(self._h[_W_CLOSED]):
            raise RingError(f"{self.path}: the daemon has stopped (the ring was closed)")
        if max_age_s is not None and max_age_s > 0 and not process_alive(int(self._h[_W_PID]),
                                                                          int(self._h[_W_START_TICKS])):
            raise RingError(f"{self.path}: the daemon is not running (writer pid {int(self._h[_W_PID])} is gone)")
        age_s = (time.monotonic_ns() - int(self._h[_W_HEARTBEAT])) * 1e-9
        if max_age_s is not None and age_s > max_age_s:
            raise RingError(f"{self.path}: stale heartbeat ({age_s:.1f} s old, limit {max_age_s} s): the daemon is "
                            "not running or hung")

    def check(self):
        """Raises RingError if the daemon restarted (new generation), stopped or hung."""
        if int(self._h[_W_GENERATION]) != self.generation:
            raise RingError(f"{self.path}: the daemon restarted (generation {self.generation} -> "
                            f"{int(self._h[_W_GENERATION])}); attach again for the new run")
        self._check_heartbeat(self.max_heartbeat_age_s)

    @property
    def head(self):
        """The number of samples published so far."""
        return int(self._h[_W_HEAD])

    @property
    def writer_pid(self):
        return int(self._h[_W_PID])

    def read(self, k, retries=16):
        """Sample k as a numpy record (DTYPE), or None if it was overwritten (lapped) or not published yet."""
        if k >= self.head:
            return None
        slot = self._slots[k % self.slot_count]
        want = 2 * k + 2
        for _ in range(retries):
            s1 = int(slot[0])
            if s1 != want:
                if s1 > want:
                    return None  # lapped: the writer is past sample k
                self.torn_retries += 1
                continue  # being written
            words = slot[1:1 + len(COLUMNS)].copy()
            if int(slot[0]) == s1:
                return words.view(DTYPE)[0]
            self.torn_retries += 1
        return None

    def latest(self):
        """The newest sample (numpy record), or None before the first one."""
        head = self.head
        return self.read(head - 1) if head else None

    def read_new(self, max_samples=None):
        """Every sample since the last call, in order, as a numpy structured array; samples overwritten before they
        could be read are skipped and counted in self.lost."""
        self.check()
        head = self.head
        end = head if max_samples is None else min(head, self.cursor + max_samples)
        if head - self.cursor > self.slot_count:
            skipped = head - self.slot_count - self.cursor
            self.lost += skipped
            self.cursor += skipped
        out = []
        while self.cursor < end:
            rec = self.read(self.cursor)
            if rec is None:
                self.lost += 1
            else:
                out.append(rec)
            self.cursor += 1
        return np.array(out, dtype=DTYPE)

    def close(self):
        self._h = self._slots = None
        self._map.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
