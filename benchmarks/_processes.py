"""What the web benchmarks need of this machine's processes: a free loopback port, and a process tree's use.

Linux only (``/proc``): each process's CPU ticks (user + system) from
``/proc/PID/stat`` and its resident pages from ``/proc/PID/statm``, summed over
a process and all its live descendants (a server and its worker processes).
"""

from __future__ import annotations

import os
import socket


def free_port() -> int:
    """A TCP port of 127.0.0.1 that nothing listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _table() -> tuple[dict, dict, dict]:
    """``(parent, cpu seconds, resident bytes)`` by pid, for every process readable in /proc."""
    ticks, page = os.sysconf("SC_CLK_TCK"), os.sysconf("SC_PAGE_SIZE")
    parents, cpu, rss = {}, {}, {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            with open(f"/proc/{entry}/statm") as f:
                resident = int(f.read().split()[1]) * page
        except (OSError, ValueError, IndexError):
            continue
        pid = int(entry)
        parents[pid], cpu[pid], rss[pid] = int(fields[1]), (int(fields[11]) + int(fields[12])) / ticks, resident
    return parents, cpu, rss


def _tree(pid: int, parents: dict) -> list[int]:
    found, todo = [], [pid]
    while todo:
        p = todo.pop()
        found.append(p)
        todo.extend(child for child, parent in parents.items() if parent == p)
    return found


def tree_cpu(pid: int, own: bool = False) -> float:
    """CPU seconds (user + system) of ``pid`` and every live descendant; with ``own``, of ``pid`` alone."""
    parents, cpu, _ = _table()
    return cpu.get(pid, 0.0) if own else sum(cpu.get(p, 0.0) for p in _tree(pid, parents))


def tree_rss(pid: int) -> int:
    """Resident bytes of ``pid`` and all its live descendants."""
    parents, _, rss = _table()
    return sum(rss.get(p, 0) for p in _tree(pid, parents))
