#!/usr/bin/env python3
"""Markdown tables for docs/PERFORMANCE.md from `moire bench --json` output (stdlib only).

    build/release/moire bench ... --json > run.json
    tools/bench_tables.py run.json [more.json ...]

Prints, per input: the machine line, one table of the frames (GPU frame / wall / passes, CPU,
memory), the bandwidth multiples, and the optional sections that are present.
"""
import json
import sys


def ms(v):
    return f"{v:.1f}"


def mb(b):
    return f"{b / (1024 * 1024):.0f}"


def frames_table(j):
    rows = [
        "| scene | config | size | triangles | GPU frame ms, median (min) | wall ms | geometry | "
        "resolve | FXAA | mips | CPU ms | CPU / GPU wall | device MB | peak RSS MB (GPU / CPU) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in j["results"]:
        size = f'{r["width"]}x{r["height"]}'
        head = f'| {r["scene"]} | {r["config"]} | {size} | {r["triangles"]} |'
        if r["status"] != "ok":
            rows.append(head + f' skipped: {r["reason"]} ||||||||||')
            continue
        g = r["gpu"]

        def p(name):
            return ms(g["passes"][name]["median_ms"]) if name in g["passes"] else "-"

        cpu = r.get("cpu") or {}
        cpu_ms = ms(cpu["ms"]["median"]) if "ms" in cpu else "-"
        ratio = f'{r["cpu_over_gpu_wall"]:.2f}' if "cpu_over_gpu_wall" in r else "-"
        rss_cpu = mb(cpu["peak_rss_bytes"]) if "peak_rss_bytes" in cpu else "-"
        rows.append(
            head
            + f' {ms(g["frame_ms"]["median"])} ({ms(g["frame_ms"]["min"])}) | {ms(g["wall_ms"]["median"])} |'
            + f' {p("geometry")} | {p("resolve")} | {p("fxaa")} | {p("mip generation")} |'
            + f' {cpu_ms} | {ratio} | {mb(g["device_memory_peak_bytes"])} |'
            + f' {mb(g["peak_rss_bytes"])} / {rss_cpu} |'
        )
    return "\n".join(rows)


def bound_table(j):
    rows = [
        "| scene | config | size | pass | pass ms | bytes read + written (MB) | bound ms | multiple |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in j["results"]:
        if r["status"] != "ok":
            continue
        for name, b in r["gpu"]["bandwidth_bound"].items():
            rows.append(
                f'| {r["scene"]} | {r["config"]} | {r["width"]}x{r["height"]} | {name} |'
                f' {ms(r["gpu"]["passes"][name]["median_ms"])} | {mb(b["bytes"])} |'
                f' {b["bound_ms"]:.2f} | {b["multiple"]:.2f} |'
            )
    return "\n".join(rows)


def main(paths):
    for path in paths:
        with open(path) as f:
            j = json.load(f)
        m, d, bw = j["machine"], j["device"], j["bandwidth"]
        print(f"### {path}\n")
        print(
            f'{m.get("cpu", "?")}, {m["hardware_threads"]} threads, {m.get("os", "")}; '
            f'{d["name"]}, {d["driver"]}; load average at start {m["load_average"]}, '
            f'at end {m.get("load_average_end")}; memcpy {bw["gb_per_s"]:.1f} GB/s '
            f'(1 thread {bw["gb_per_s_1_thread"]:.1f}, {bw["threads"]} threads '
            f'{bw["gb_per_s_all_threads"]:.1f}); {j["frames"]} GPU frames after 1 warm-up.\n'
        )
        print(frames_table(j) + "\n")
        if any(r["status"] == "ok" and r["gpu"]["bandwidth_bound"] for r in j["results"]):
            print(bound_table(j) + "\n")
        if "cpu_scaling" in j:
            c = j["cpu_scaling"]
            print(
                f'CPU reference, {c["config"]} at {c["width"]}x{c["height"]}: 1 thread '
                f'{ms(c["threads"][0]["ms"])} ms, 2 threads {ms(c["threads"][1]["ms"])} ms, '
                f'speed-up {c["speedup_2_over_1"]:.2f}x. Fit t = {c["fit"]["intercept_ms"]:.2f} ms + '
                f'{c["fit"]["ns_per_pixel_sample"]:.2f} ns x pixels x samples, '
                f'R^2 = {c["fit"]["r2"]:.4f}:\n'
            )
            print("| size | pixels x samples | measured ms | fit ms |\n|---|---|---|---|")
            for p in c["fit"]["points"]:
                print(
                    f'| {p["width"]}x{p["height"]} | {p["pixels_x_samples"]:.0f} | {ms(p["ms"])} |'
                    f' {ms(p["fit_ms"])} |'
                )
            print()
        if "startup" in j:
            s = j["startup"]
            print(
                f'Start-up (`moire render` at {s["size"]}, median of {s["runs"]}): empty caches '
                f'{ms(s["cold_ms"]["median"])} ms, both caches warm {ms(s["warm_ms"]["median"])} ms '
                f'({s["cold_over_warm"]:.2f}x), SPIR-V cache only '
                f'{ms(s["spirv_cache_only_ms"]["median"])} ms.\n'
            )
        if "render_rss" in j:
            s = j["render_rss"]
            print(
                f'Peak RSS of `moire render` {s["size"]} MSAA 4x: GPU path '
                f'{mb(s["gpu"]["peak_rss_bytes"])} MB, CPU path {mb(s["cpu"]["peak_rss_bytes"])} MB.\n'
            )
        if "mip_generation" in j:
            g = j["mip_generation"]
            print(
                f'Mip generation {g["size"]}x{g["size"]} RGBA8: blit chain '
                f'{ms(g["blit"]["ms"]["median"])} ms, compute box '
                f'{ms(g["compute_box"]["ms"]["median"])} ms (median).\n'
            )
        if "envmap" in j:
            e = j["envmap"]
            print(f'Envmap conversion {e["from"]} -> {e["to"]}: {e["ms"]["median"]:.2f} ms.\n')


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
