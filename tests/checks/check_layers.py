#!/usr/bin/env python3
"""The layers of core/, checked from the sources and from the compiled objects.

usage: check_layers.py SOURCE_DIR [OBJECT_DIR]

1. Includes. Each folder of core/ is a layer; a file may include its own layer and the layers below
   it, never one above (the order is LAYERS, ground floor first), and core/ includes nothing from
   io/ or drivers/. io/ may include core/; drivers/ may include io/ and core/.
2. Objects (with OBJECT_DIR, the compiled objects of the core library): an object that calls a
   function defined in another is above it; no two objects may call each other, directly or round
   a longer cycle (the strong components of the call graph are single objects). Weak symbols
   (inline functions, templates) are defined in every object that uses them and make no edge.

Exit 0 when both hold; otherwise each violation is printed and the exit code is 1.
"""
import os
import re
import subprocess
import sys

LAYERS = ["base", "scene", "rock", "sph", "pick", "analysis", "convert", "coupling", "sim"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def core_includes(src):
    core = os.path.join(src, "core")
    for layer in sorted(os.listdir(core)):
        folder = os.path.join(core, layer)
        if not os.path.isdir(folder):
            continue
        for name in sorted(os.listdir(folder)):
            if name.endswith((".h", ".cpp")):
                path = os.path.join(folder, name)
                with open(path, encoding="utf-8") as f:
                    for target in INCLUDE.findall(f.read()):
                        yield layer, f"core/{layer}/{name}", target


def include_violations(src):
    bad = []
    for layer, path, target in core_includes(src):
        if layer not in LAYERS:
            bad.append(f"{path}: its folder '{layer}' is not a layer (add it to LAYERS in order)")
            continue
        head = target.split("/")[0] if "/" in target else None
        if head is None or not os.path.exists(os.path.join(src, "core", target)):
            bad.append(f"{path}: includes \"{target}\", which is not in core/")
            continue
        if head not in LAYERS:
            bad.append(f"{path}: includes \"{target}\" from '{head}', which is not a layer")
        elif LAYERS.index(head) > LAYERS.index(layer):
            bad.append(f"{path}: includes \"{target}\": '{head}' is above '{layer}'")
    return bad


def symbols(obj):
    """The object's strong definitions and its undefined references (mangled names, no spaces)."""
    out = subprocess.run(["nm", "--format=posix", obj], check=True, capture_output=True, text=True).stdout
    defined, used = set(), set()
    for line in out.splitlines():
        fields = line.split()
        if len(fields) < 2:
            continue
        name, kind = fields[0], fields[1]
        if kind == "U":
            used.add(name)
        elif kind in "TDBR":
            defined.add(name)
    return defined, used


def strong_components(graph):
    index, low, stack, on, comps, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            comps.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return comps


def object_violations(objdir):
    objects = []
    for root, _, files in os.walk(objdir):
        objects += [os.path.join(root, f) for f in files if f.endswith(".o")]
    if not objects:
        return [f"{objdir}: no object files"]
    names = {o: os.path.relpath(o, objdir).removesuffix(".o") for o in objects}
    table = {o: symbols(o) for o in objects}
    owner = {}
    for o, (defined, _) in table.items():
        for s in defined:
            owner[s] = o
    graph = {names[o]: set() for o in objects}
    for o, (_, used) in table.items():
        for s in used:
            if s in owner and owner[s] != o:
                graph[names[o]].add(names[owner[s]])
    return [f"objects that call each other: {' <-> '.join(c)}" for c in strong_components(graph) if len(c) > 1]


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__)
        return 2
    bad = include_violations(sys.argv[1])
    if len(sys.argv) == 3:
        bad += object_violations(sys.argv[2])
    for b in bad:
        print(b)
    print(f"check_layers: {len(bad)} violation(s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
