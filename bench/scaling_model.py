#!/usr/bin/python3
"""The distributed transfer's time per stage on N nodes, modelled (docs/distributed.md).

  python3 bench/scaling_model.py

Compute: each stage's time measured on one node (this 2-core machine, the Table 9.4 run's
sidecars), divided by N but for the lobe bases (process 0's alone). Communication: the
bytes brt-compress-mpi exchanges (the same record sizes it writes, checked against the
bytes brt_transfer_bench --processes measured), over one link per node of the stated
bandwidth: a stage's chunks gathered to process 0 cross its link once ((N - 1) / N of the
stage's records); an order a bounce reads, and each coding's features, are broadcast to
every other node (binomial tree: log2 N rounds of the whole); every round of a coding
all-gathers the cluster bases (gathered to process 0, then broadcast). Memory per process:
the larger of the order a bounce reads and an object's features."""

import math

GB = 1e9


def records(objects, lobes, rank, grey):
    """Bytes of each stage's records (compressor/transfer/transfer_stages.cpp's layouts)."""
    sample = sum(min(o["vertices"], 2048) * (24 + o["rows"] * lobes * 4) for o in objects)
    direct = sum(o["vertices"] * (24 + o["rows"] * rank * 4) for o in objects)
    bounce = sum(o["vertices"] * (8 + (1 if grey else 3) * o["rows"] * rank * 4) for o in objects)
    bases = sum(lobes * rank * 4 for _ in objects)
    return {"sample": sample, "bases": bases, "direct": direct, "bounce": bounce}


# Codings per object (its CTA and K-CTA together, the bounce twin, the direct light alone),
# and what a coding all-gathers in units of its cluster bases (the fits' bases each round,
# k-means' centres each iteration): 1.9, from the level-2 bunny's compression at 2
# processes, which exchanged 3729 MB: its features (3192 MB, broadcast once) and 537 MB =
# 1.5 x 1.9 x its 191 MB of bases (docs/distributed.md).
CODINGS, ROUNDS = 3, 1.9
VERTEX_RANK = 12


def coding_bytes(objects, rank):
    """An object's features (3 channels x rows x lobe rank floats a vertex) and every
    cluster's basis (features x vertex rank floats; a cluster per 200 vertices, at most 180)."""
    features = sum(o["vertices"] * 3 * o["rows"] * rank * 4 for o in objects)
    bases = sum(min(180, max(1, o["vertices"] // 200)) * 3 * o["rows"] * rank * VERTEX_RANK * 4 for o in objects)
    return features, bases


def model(name, objects, lobes, rank, bounces, seconds, grey=False, bandwidth=1.25 * GB):
    r = records(objects, lobes, rank, grey)
    features, bases = coding_bytes(objects, rank)
    print(f"\n{name}: {sum(o['vertices'] for o in objects)} vertices, {lobes} SRBFs, lobe rank {rank}, {bounces} bounces; "
          f"records: sample {r['sample'] / GB:.2f} GB, direct order {r['direct'] / GB:.2f} GB, each bounce "
          f"{r['bounce'] / GB:.2f} GB; link {bandwidth * 8 / GB:.0f} Gb/s")
    print("| nodes | lobe sample | lobe bases | direct | bounces | compression | total | exchanged | "
          "memory per process |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n in (1, 16, 64, 256):
        share = (n - 1) / n
        tree = math.ceil(math.log2(n)) if n > 1 else 0
        gather = {s: share * r[s] / bandwidth for s in ("sample", "direct", "bounce")}
        # Bounce b reads the order before it: the direct order, then each bounce's.
        orders = [r["direct"]] + [r["bounce"]] * (bounces - 1)
        broadcast = sum(tree * o / bandwidth for o in orders[:bounces])
        t = {"sample": seconds["lobe_sample"] / n + gather["sample"],
             "bases": seconds["lobe_bases"] + tree * r["bases"] / bandwidth,
             "direct": seconds["direct"] / n + gather["direct"],
             "bounces": seconds["bounces"] / n + bounces * gather["bounce"] + broadcast,
             "compression": seconds["compression"] / n
             + (CODINGS * features * tree + ROUNDS * bases * (share + tree)) / bandwidth}
        exchanged = (share * (r["sample"] + r["direct"] + bounces * r["bounce"])
                     + (n - 1) * (r["bases"] + sum(orders[:bounces]) + CODINGS * features)
                     + ROUNDS * bases * (share + n - 1)) if n > 1 else 0
        held = max([features] + orders[:bounces])
        print(f"| {n} | {t['sample']:.0f} s | {t['bases']:.0f} s | {t['direct']:.0f} s | {t['bounces']:.0f} s | "
              f"{t['compression']:.0f} s | {sum(t.values()) / 60:.1f} min | {exchanged / GB:.0f} GB | "
              f"{held / GB:.1f} GB |")


# BunnyPlane as Table 9.4's run has it (bunny 32402 + fiber plane 65536 + ground 8281, 2562
# SRBFs), its stages measured there (transfer_kcta.brt.json; the compression: its CTA and
# K-CTA codings, their bounce twins and the direct-only one, 1531 s).
bunny_plane = [{"vertices": 32402, "rows": 128}, {"vertices": 65536, "rows": 128}, {"vertices": 8281, "rows": 1}]
measured = {"lobe_sample": 34.0, "lobe_bases": 71.8, "direct": 77.2, "bounces": 197.0, "compression": 1531.3}
model("BunnyPlane", bunny_plane, 2562, 64, 2, measured)
model("BunnyPlane, 100 Gb/s", bunny_plane, 2562, 64, 2, measured, bandwidth=12.5 * GB)

# A 1-million-vertex object with a 128-row material at 2562 SRBFs: BunnyPlane's per-vertex
# stage times scaled by the vertices (the lobe sample and bases per object as BunnyPlane's
# two bi-scale objects'; the compression by vertices, its clusters capped at 180).
scale = 1e6 / sum(o["vertices"] for o in bunny_plane)
million = {"lobe_sample": measured["lobe_sample"] / 2, "lobe_bases": measured["lobe_bases"] / 2,
           "direct": measured["direct"] * scale, "bounces": measured["bounces"] * scale,
           "compression": measured["compression"] * scale}
model("1M-vertex object", [{"vertices": 1000000, "rows": 128}], 2562, 64, 2, million)
