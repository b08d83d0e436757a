"""Order of evaluation: every stage after the stages whose signals it reads.

Stages exchange signals; a stage that reads a slot runs after every stage that writes it. A cycle
of stages is an algebraic loop. It is allowed only when one of its stages declares
``iterations > 0`` (it closes the loop, e.g. normal loads that depend on the creep forces they
cause) and a seed stage gives that stage's signals a first value: the loop then runs as the fixed
point iteration

    seed; body; (closing stage; body) × iterations

with the body the loop's other stages in their own signal order. Sums written inside a loop are
zeroed at the start of each pass, so all their writers must be inside it.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass, field


class ScheduleError(ValueError):
    """Stages whose signals cannot be ordered."""


@dataclass
class Step:
    kind: int
    stage: object  # components.base.Stage


@dataclass
class Loop:
    closing: Step
    body: list[Step]
    iterations: int
    zero_ranges: list[tuple[int, int]] = field(default_factory=list)  # sums re-zeroed per pass


def _components(nodes, edges):
    """Strongly connected components (Tarjan), each a list of node indices."""
    index, low, on_stack, stack, result = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            result.append(sorted(component))

    for v in nodes:
        if v not in index:
            visit(v)
    return result


def _topological(nodes, edges):
    """Kahn's order of ``nodes`` under ``edges`` (restricted to nodes), ties by index."""
    members = set(nodes)
    indegree = {v: 0 for v in nodes}
    for v in nodes:
        for w in edges[v]:
            if w in members:
                indegree[w] += 1
    ready = [v for v in nodes if indegree[v] == 0]
    heapq.heapify(ready)
    order = []
    while ready:
        v = heapq.heappop(ready)
        order.append(v)
        for w in edges[v]:
            if w in members:
                indegree[w] -= 1
                if indegree[w] == 0:
                    heapq.heappush(ready, w)
    return order


def _ranges(slots):
    """Sorted slots → (start, count) runs."""
    runs = []
    for slot in sorted(slots):
        if runs and runs[-1][0] + runs[-1][1] == slot:
            runs[-1] = (runs[-1][0], runs[-1][1] + 1)
        else:
            runs.append((slot, 1))
    return runs


def order_stages(stages, sum_slots: set, signal_names: list) -> list:
    """The schedule: a list of :class:`Step` and :class:`Loop` in evaluation order.

    stages: (kind index, Stage, read slots, written slots) in declaration order. Seeds come
    directly before their loop; "output" stages are placed like the others (the evaluation runs
    them only when it samples results).
    """
    seeds = [s for s in stages if s[1].role == "seed"]
    nodes = [s for s in stages if s[1].role != "seed"]
    writers: dict[int, list[int]] = {}
    for v, (_, stage, _, writes) in enumerate(nodes):
        for slot in writes:
            writers.setdefault(slot, []).append(v)
    for slot, who in writers.items():
        if slot not in sum_slots and len(who) > 1:
            names = [f"{nodes[v][1].name}" for v in who]
            raise ScheduleError(f"signal {signal_names[slot]!r} is written by several stages: {names}")
    edges = {v: set() for v in range(len(nodes))}
    for w, (_, _, reads, _) in enumerate(nodes):
        for slot in reads:
            for v in writers.get(slot, ()):
                if v != w:
                    edges[v].add(w)
    # components numbered by their first stage, so ties keep the declaration order
    components = sorted(_components(range(len(nodes)), edges), key=min)
    where = {v: c for c, members in enumerate(components) for v in members}
    condensed = {c: set() for c in range(len(components))}
    for v, targets in edges.items():
        for w in targets:
            if where[v] != where[w]:
                condensed[where[v]].add(where[w])
    ordered = _topological(list(range(len(components))), condensed)
    schedule = []
    for c in ordered:
        members = components[c]
        if len(members) == 1 and members[0] not in edges[members[0]]:
            kind, stage, _, _ = nodes[members[0]]
            schedule.append(Step(kind, stage))
            continue
        schedule += _loop(members, nodes, edges, seeds, writers, sum_slots, signal_names)
    return schedule


def _loop(members, nodes, edges, seeds, writers, sum_slots, signal_names):
    names = [nodes[v][1].name for v in members]
    closing = [v for v in members if nodes[v][1].iterations > 0]
    if len(closing) != 1:
        raise ScheduleError(f"stages {names} form an algebraic loop; exactly one of them must "
                            f"declare iterations > 0 to close it (found {len(closing)})")
    closer = closing[0]
    if any(nodes[v][1].role in ("output", "event") for v in [closer, *members]):
        raise ScheduleError(f"output and event stages cannot be part of the algebraic loop {names}")
    body_nodes = [v for v in members if v != closer]
    inner = {v: {w for w in edges[v] if w != closer} for v in body_nodes}
    body = _topological(body_nodes, inner)
    if len(body) != len(body_nodes):
        raise ScheduleError(f"stages {names}: the loop has a cycle that does not pass through "
                            f"{nodes[closer][1].name!r}")
    closer_writes = nodes[closer][3]
    seed = [s for s in seeds if s[3] and s[3] <= closer_writes]
    if len(seed) != 1:
        raise ScheduleError(f"the algebraic loop closed by {nodes[closer][1].name!r} needs one seed "
                            f"stage writing its signals (found {len(seed)})")
    inside = set(members)
    sums = set()
    for v in members:
        for slot in nodes[v][3] & sum_slots:
            outside = [w for w in writers[slot] if w not in inside]
            if outside:
                raise ScheduleError(
                    f"sum {signal_names[slot]!r} is added to inside the loop {names} and outside "
                    f"it (by {nodes[outside[0]][1].name!r}); split it into two sums")
            if v == closer:
                raise ScheduleError(f"the closing stage {nodes[closer][1].name!r} may not add to sums")
            sums.add(slot)
    loop = Loop(Step(nodes[closer][0], nodes[closer][1]), [Step(nodes[v][0], nodes[v][1]) for v in body],
                nodes[closer][1].iterations, _ranges(sums))
    return [Step(seed[0][0], seed[0][1]), loop]


def flatten(schedule) -> list[Step]:
    """Every step once, loops included (for dependency analyses)."""
    steps = []
    for entry in schedule:
        if isinstance(entry, Loop):
            steps += entry.body + [entry.closing]
        else:
            steps.append(entry)
    return steps
