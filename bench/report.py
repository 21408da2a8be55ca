"""The Markdown report of bench/run_bench.py (OUT/PERFORMANCE.md) from its results dict."""
import math
import statistics


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def fmt(x, p=2):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    return f"{x:.{p}f}"


def fmt_list(xs, p=2):
    xs = [x for x in xs if x is not None]
    return ", ".join(fmt(x, p) for x in xs) if xs else "–"


def mega(x):
    return None if x is None else x / 1e6


def settled_time(b):
    """The simulated settling time: the saved sample's clock, else the last progress line."""
    if b.get("settle_time_s") is not None:
        return f"{fmt(b['settle_time_s'], 3)} ({b['settle_steps']} steps)"
    return f"≈ {fmt(b.get('settle_time_last_progress_s'), 2)} (last progress line)"


def perContact(summary, n0, n1, case):
    """Contacts per second at n0 ÷ at n1 for each code, and touching pairs per disk at n0, n1
    (rhizodem's count), from the summary; None without the counts."""
    a, b = summary.get(str(n0), {}).get(case), summary.get(str(n1), {}).get(case)
    if not a or not b:
        return None
    out = {}
    for code in ("rhizodem", "lammps"):
        c0, c1 = a.get(f"{code}_contacts_per_s"), b.get(f"{code}_contacts_per_s")
        if not c0 or not c1:
            return None
        out[code] = c0 / c1
    out["z"] = [a["rhizodem_contacts_per_s"] * a["rhizodem_ns"] * 1e-9,
                b["rhizodem_contacts_per_s"] * b["rhizodem_ns"] * 1e-9]
    return out


def resultLines(R):
    """The machine-readable result lines: the report's Result block and the last lines of the
    bench's stdout."""
    L = []
    sc = R["scaling"].get("static")
    if sc:
        L.append(f"per_particle_cost_ratio N={sc['n_large']}/{sc['n_small']} {sc['rhizodem']:.2f}")
        per = perContact(R["summary"], sc["n_small"], sc["n_large"], "static")
        if per:
            L.append(f"per_contact_cost_ratio N={sc['n_large']}/{sc['n_small']} {per['rhizodem']:.2f}")
    ip = R.get("scaling_in_process")
    if ip:
        L.append(f"per_particle_cost_ratio_in_process N={ip['n_large']}/{ip['n_small']} "
                 f"{ip['rhizodem']:.2f}")
        if ip.get("copies"):
            c = ip["copies"]
            L.append(f"per_particle_cost_ratio_copies_in_process N={c['n']}/{ip['n_small']} "
                     f"{c['over_small']:.2f}")
    if R.get("root_vs"):
        L.append(f"root_run_speedup_vs_{R['root_vs']['short']} {R['root_vs']['speedup']:.2f}")
    for n in R["meta"]["sizes"]:
        L.append(f"speedup_vs_lammps N={n} {R['summary'][str(n)]['static']['ratio']:.2f}")
    return L


def structure_table(beds):
    """The settled beds' contacts by height (bed_structure in beds.py), with what they
    say about touching pairs per disk growing with N; None for results without them."""
    rows = {n: b["structure"] for n, b in beds.items() if b.get("structure")}
    if not rows:
        return None
    L = ["The settled beds as the timed runs start (from `bedN.data`; Z = 2 × touching pairs / N, "
         "bands by the height of a disk's centre):\n",
         "| N | bed height [m] | Z | Z, bottom quarter | Z, top quarter | mean overlap 1 − d/(R_i+R_j) |",
         "|---|---|---|---|---|---|"]
    for n, s in rows.items():
        L.append(f"| {n} | {fmt(s['height_m'], 3)} | {fmt(s['z'], 3)} | "
                 f"{fmt(s['z_bottom_quarter'], 3)} | {fmt(s['z_top_quarter'], 3)} | "
                 f"{s['mean_overlap']:.2e} |")
    ns = sorted(rows, key=int)
    lo, hi = rows[ns[0]], rows[ns[-1]]
    if len(ns) > 1 and hi["z"] > lo["z"]:
        deeper = (hi["height_m"] > lo["height_m"] and hi["mean_overlap"] > lo["mean_overlap"]
                  and hi["z_bottom_quarter"] > hi["z_top_quarter"])
        why = (" The larger bed is deeper, its contacts overlap more and its bottom quarter has "
               "more contacts per disk than its top: the weight above presses it into more "
               "contacts, so each of its disks has more work than in the small bed (the same "
               "beds in both codes)." if deeper else "")
        L.append(f"\nZ grows from {fmt(lo['z'], 3)} at N={ns[0]} to {fmt(hi['z'], 3)} at "
                 f"N={ns[-1]} ({fmt(hi['z'] / lo['z'])}×).{why}\n")
    else:
        L.append("")
    return "\n".join(L)


def perParticleVerdict(sc, ip, target):
    """The per-particle target of issue 11 (N=96000 against 1500), judged on the figure
    measured in one process when the run has it: the separately timed sizes run minutes
    apart and may see different spells of a shared machine."""
    if sc["n_large"] < 96000:
        return (f"Per-particle cost ratio (issue 11: at most {target:g} at N=96000/1500): rhizodem "
                f"{fmt(sc['rhizodem'])} at N={sc['n_large']}/{sc['n_small']}; the target is for "
                f"N=96000/1500, which this run does not have.\n")
    same = ip and ip["n_large"] == sc["n_large"] and ip["n_small"] == sc["n_small"]
    judged = ip["rhizodem"] if same else sc["rhizodem"]
    text = (f"Per-particle cost ratio (issue 11: at most {target:g} at N=96000/1500): rhizodem "
            f"{fmt(sc['rhizodem'])} timed size by size")
    if same:
        text += f", {fmt(ip['rhizodem'])} in one process (below; the figure judged)"
    text += f"; {'met' if judged <= target else 'not met'}.\n"
    if same and abs(sc["rhizodem"] / ip["rhizodem"] - 1.0) > 0.1:
        text += ("\nThe two differ by more than 10 %: the sizes timed one after the other ran in "
                 "different spells of the machine (compare LAMMPS's ns/particle-step with other "
                 "runs), so the size-by-size ratio of this run says little.\n")
    return text


def copiesInProcess(ip):
    """The in-process ratio parted into the cost of the larger data and the larger bed's own
    work, from the control's copies of the small bed stepped with the beds."""
    c, n0, n1 = ip["copies"], ip["n_small"], ip["n_large"]
    z = ip.get("z", {})
    return (f"In the same process, the control below ({c['copies']} copies of the N={c['from_n']} "
            f"bed side by side, N={c['n']}: the large N with the small bed's contacts, Z "
            f"{fmt(c['z'])} against {fmt(z.get(str(n0)))} in the N={n0} bed and "
            f"{fmt(z.get(str(n1)))} in the N={n1} bed, counted at the last step): "
            f"{fmt(c['ns'])} ns. The larger data alone costs {fmt(c['over_small'])}× the small "
            f"bed per particle-step (copies ÷ N={n0}); the N={n1} bed costs "
            f"{fmt(c['bed_over_copies'])}× the copies (its own packing, the Z above), and "
            f"{fmt(c['over_small'])} × {fmt(c['bed_over_copies'])} = {fmt(ip['rhizodem'])}.\n")


def beds_table(beds):
    L = ["How the settled beds were made (rhizodem `bench-run --settle`, its automatic δt = "
         "safety × the stable bound; cached in OUT):\n",
         "| N | settle scene | criterion: mean speed < ·√(g⟨d⟩), held | settling safety | "
         "simulated time [s] | wall time [s] | date |", "|---|---|---|---|---|---|---|"]
    for n, b in beds.items():
        st = b.get("settle") or {}
        start = (f", from 2 × 2 copies of the settled N={b['tiled_from']} bed"
                 if b.get("tiled_from") else "")
        L.append(f"| {n} | `{b.get('settle_scene', 'bench/scenes/full.yaml')}`{start} | "
                 f"{st.get('speed_ratio', '?')}, {st.get('hold_tg', '?')} t_g | {b.get('safety', '?')} | "
                 f"{settled_time(b)} | "
                 f"{fmt(b.get('settle_wall_s'), 0)} | {b.get('date', '?')} |")
    return "\n".join(L) + "\n"


def same_work_table(results):
    if not results:
        return ""
    L = ["Checks (medians over the reps; the bench exits with status 1 and names each failed "
         "check; tolerances: bench/README.md, \"Same work\"):\n",
         "| quantity | case | N | rhizodem | LAMMPS | tolerance on the difference | rule | result |",
         "|---|---|---|---|---|---|---|---|"]
    for r in results:
        def v(x):
            return "–" if x is None else f"{x:.4g}"
        L.append(f"| {r['quantity']} | {r['case']} | {r['n']} | {v(r['rhizodem'])} | {v(r['lammps'])} | "
                 f"{v(r['tolerance'])} | {r['rule']} | {'ok' if r['ok'] else '**FAILED**'} |")
    return "\n".join(L) + "\n"


def root_vs_section(rv):
    L = [f"## The root run against the start of issue 11 ({rv['short']})\n",
         f"The default root run (`rhizodem_cli grow config/grow_default.yaml --sample "
         f"config/samples/reference.sample --set root.max_depth={rv['depth']:g} --quiet`, each build "
         f"with its own commit's config files) with a Release build of {rv['short']} (git worktree "
         f"`{rv['worktree']}`, catkin_make of rhizodem_cli) and the current build, alternately, "
         f"{rv['reps']} reps each. ns per particle-step = cpu_seconds (the growth loop's thread, "
         f"summary.yaml) / (steps · particles); the two builds may take different time steps, so "
         f"the steps of each are shown.\n",
         "| build | CPU s (each rep) | steps | dt [s] | root substeps | particles | ns/particle-step (median) |",
         "|---|---|---|---|---|---|---|"]
    for which, label in (("old", rv["short"]), ("new", "current")):
        rs = rv["runs"][which]
        L.append(f"| {label} | {fmt_list([r['cpu_seconds'] for r in rs], 2)} | "
                 f"{', '.join(str(int(r['steps'])) for r in rs)} | {rs[0]['dt']:.4g} | "
                 f"{int(rs[0]['substeps'] or 0)} | {int(rs[0]['particles'])} | "
                 f"{fmt(rv['old_ns' if which == 'old' else 'new_ns'], 1)} |")
    L.append(f"\nRatio {rv['short']} ÷ current: **{fmt(rv['speedup'])}** (issue 11 asks for at least 2).\n")
    return "\n".join(L)


def report(R, effect_variants):
    m, S = R["meta"], R["summary"]
    sizes = m["sizes"]
    L = []
    L.append("# rhizodem vs LAMMPS: performance\n")
    L.append(f"Generated by `{m['command']}` (bench/run_bench.py); raw data in `results.json`.\n")
    total_ps = sum(r["steps"] * r["n"] for r in R["runs"])
    L.append(f"Size of the runs: N = {', '.join(map(str, sizes))} disks, "
             f"{m['reps']} repetitions per code and case, "
             f"{len(R['runs'])} timed runs in all ({total_ps:.3g} particle-steps), "
             f"total bench wall time {m['total_wall_s'] / 60:.1f} min"
             f"{' (--quick)' if m['quick'] else ''}.\n")
    L.append("## Setup\n")
    mc = m["machine"]
    L.append("| item | value |\n|---|---|")
    L.append(f"| machine | {mc.get('model')} — {mc.get('cores')} CPUs"
             f"{' (' + str(mc.get('threads_per_core')) + ' thread/core)' if mc.get('threads_per_core') else ''}"
             f", host {mc.get('host')} |")
    L.append(f"| date | {m['date']} |")
    L.append(f"| code version | `{m['code_version']}` (git describe --always --dirty); "
             f"rhizodem_cli sha256 {m.get('rhizodem_cli_sha256', '?')} |")
    L.append(f"| LAMMPS | {m['lammps_version']} (`{m['lammps_binary']}`), deck bench/lammps/in.bench2d |")
    L.append(f"| threads | {m['threads']} |")
    L.append(f"| load average (start → end) | {m['loadavg_start']} → {m['loadavg_end']} |")
    p0 = R["params"][str(sizes[0])]
    L.append(f"| contact law | K_n = K_t = {p0['kn']:g} N/m, α_n = {p0['alpha_n']:g}, μ = μ_wall = "
             f"{p0['mu']:g}, δt = {p0['dt']:g} s (both codes), skin {p0['skin']:g} m, "
             f"neighbor check every step |")
    gl = ", ".join(f"N={n}: γ_n = γ_t = {R['params'][str(n)]['gn']:.5g} 1/s (pairs), "
                   f"{R['params'][str(n)]['gnw']:.5g} 1/s (walls)" for n in sizes)
    L.append(f"| LAMMPS damping | {gl} |")
    L.append("")
    L.append(
        "Both codes run the same scene: disks of density 2600 kg/m³ with m = ρπR² and I = mR²/2 "
        "(LAMMPS: `set group all density/disc 2600`, `fix nve/sphere disc`, `dimension 2`, "
        "`fix enforce2d`), linear spring-dashpot normal force, tangential spring with history "
        "and Coulomb friction, frictional floor and side walls (LAMMPS `fix wall/gran "
        "hooke/history`), gravity. rhizodem's damping is f_n = −2α_n√(m_eff K_n)v_n (approach "
        "only), LAMMPS's is −m_eff γ_n v_n; they are equal for one m_eff, so LAMMPS gets "
        "γ_n = 2α_n√(K_n/m_eff) with m_eff = ⟨m⟩/2 of the mean pair (⟨m⟩ = ρπ⟨R²⟩ of the "
        "configuration), and γ_t = γ_t-factor·2α_n√(K_t/m_eff) (= γ_n here). Walls count as "
        "infinite mass (m_eff = m_i) in both codes, so the wall fixes get m_eff = ⟨m⟩. "
        "Remaining differences of the law: LAMMPS also damps during separation (rhizodem only "
        "on approach), and the dashpot matches exactly only for the mean pair; neither changes "
        "the per-contact work.\n")
    L.append(
        "Configurations: the lattice of `shared/anchors/gen_lattice.py N NCOL` (seed 12345; "
        "`.txt` for rhizodem, `.data` for LAMMPS) for **sediment** (the first S steps after "
        "release from the lattice); the lattice settled once by rhizodem (its automatic δt), "
        "saved as `bedN.sample` and exported as `bedN.data`, for **static** (rhizodem "
        "`bench-run --sample bedN.sample --dt 3e-7`, LAMMPS reads `bedN.data`; both start "
        "with no tangential spring history). Each rep runs both codes, alternating which goes "
        "first. rhizodem's time is its step loop (steady_clock), LAMMPS's the `Loop time` of "
        "the timed `run`. ns per particle-step = time / (steps · N).\n")
    if R.get("beds"):
        L.append(beds_table(R["beds"]))
        st = structure_table(R["beds"])
        if st:
            L.append(st)
    for case, title in (("static", "Settled bed (static)"), ("sediment", "Sedimentation from the lattice")):
        if not any(case in S[str(n)] for n in sizes):
            continue
        L.append(f"## {title}\n")
        L.append("| N | steps timed | reps | rhizodem median s | LAMMPS median s | rhizodem ns/particle-step "
                 "| LAMMPS ns/particle-step | rhizodem Mparticle-steps/s | LAMMPS Mparticle-steps/s "
                 "| rhizodem Mcontacts/s | LAMMPS Mcontacts/s | ratio (rhizodem/LAMMPS) |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for n in sizes:
            s = S[str(n)][case]
            L.append(f"| {n} | {s['steps']} | {s['reps']} | {fmt(s['rhizodem_s'], 3)} "
                     f"({fmt_list(s['rhizodem_s_all'], 3)}) | {fmt(s['lammps_s'], 3)} "
                     f"({fmt_list(s['lammps_s_all'], 3)}) | {fmt(s['rhizodem_ns'], 1)} | "
                     f"{fmt(s['lammps_ns'], 1)} | {fmt(s['rhizodem_psps'] / 1e6, 1)} | "
                     f"{fmt(s['lammps_psps'] / 1e6, 1)} | {fmt(mega(s.get('rhizodem_contacts_per_s')), 1)} | "
                     f"{fmt(mega(s.get('lammps_contacts_per_s')), 1)} | **{fmt(s['ratio'])}** |")
        L.append("")
        L.append("Contacts per second: touching particle pairs at the end of the timed run (each "
                 "code's own count; on a bed at rest the same pairs touch at every step) × steps ÷ "
                 "the timed loop's seconds.")
        L.append("")
        L.append("Stage split (medians; ns per particle-step, and share of the timed loop):\n")
        L.append("| N | rhizodem integrate | rhizodem neighbors | rhizodem forces | LAMMPS Pair | "
                 "LAMMPS Neigh | LAMMPS Modify (walls, gravity, nve, enforce2d) | LAMMPS Comm+Output+Other |")
        L.append("|---|---|---|---|---|---|---|---|")
        for n in sizes:
            s = S[str(n)][case]
            k = s["steps"] * n / 1e9

            def cell(v, tot):
                return f"{fmt(v / k, 1)} ({100 * v / tot:.0f} %)" if v is not None and tot else "–"
            rt, lt = s["rhizodem_s"], s["lammps_s"]
            other = sum(s.get(f"lammps_{x}_s", 0.0) for x in ("comm", "output", "other"))
            L.append(f"| {n} | {cell(s['rhizodem_integrate_s'], rt)} | {cell(s['rhizodem_neighbors_s'], rt)} "
                     f"| {cell(s['rhizodem_forces_s'], rt)} | {cell(s.get('lammps_pair_s'), lt)} | "
                     f"{cell(s.get('lammps_neigh_s'), lt)} | {cell(s.get('lammps_modify_s'), lt)} | "
                     f"{cell(other, lt)} |")
        L.append("")
        sc = R["scaling"].get(case)
        if sc:
            def verdict(x):
                return "linear (within 20 %)" if abs(x - 1) <= 0.2 else (
                    "super-linear" if x > 1 else "sub-linear")
            L.append(f"Linear in N? ns/particle-step at N={sc['n_large']} ÷ at N={sc['n_small']}: "
                     f"rhizodem {fmt(sc['rhizodem'])} ({verdict(sc['rhizodem'])}), "
                     f"LAMMPS {fmt(sc['lammps'])} ({verdict(sc['lammps'])}).\n")
            if case == "static":
                L.append(perParticleVerdict(sc, R.get("scaling_in_process"),
                                            R.get("per_particle_target", 1.15)))
                per = perContact(R["summary"], sc["n_small"], sc["n_large"], case)
                if per:
                    L.append(f"The same per touching pair (contacts per second at N={sc['n_small']} "
                             f"÷ at N={sc['n_large']}): rhizodem {fmt(per['rhizodem'])}, "
                             f"LAMMPS {fmt(per['lammps'])}; the larger bed has "
                             f"{fmt(per['z'][1] / per['z'][0])}× the touching pairs per disk "
                             f"({fmt(per['z'][0])} against {fmt(per['z'][1])}).\n")
                ip = R.get("scaling_in_process")
                if ip:
                    ns = ip["ns"]
                    L.append(f"Measured in one process (`rhizodem_cli bench-ab`: the beds stepped in "
                             f"turn, about {ip['work']:.3g} particle-steps each per round, "
                             f"{ip['rounds']} rounds, medians; every size sees the same spells of "
                             f"the machine): " + ", ".join(f"{fmt(ns[str(n)])} ns at N={n}"
                                                         for n in ip["sizes"]) +
                             f"; N={ip['n_large']}/{ip['n_small']}: rhizodem "
                             f"{fmt(ip['rhizodem'])}.\n")
                    if ip.get("copies"):
                        L.append(copiesInProcess(ip))
    L.append("## Same work?\n")
    L.append("Contacts per particle Z = 2·(touching particle pairs)/N (walls excluded) at the start "
             "(static: from the bed's geometry; sediment: the lattice has none) and at the end of "
             "each timed run; neighbor-list builds during the timed run; kinetic energy per "
             "particle at the end, against a scale: static, ⟨m⟩g⟨d⟩ (a grain's potential energy "
             "over one diameter); sediment, ½⟨m⟩(g·S·δt)² (free fall over the timed window).\n")
    have_rke = any("ke_end_rhizodem_per_particle" in c for n in sizes
                   for c in R["checks"][str(n)].values())
    L.append("| case | N | Z start | Z end rhizodem | Z end LAMMPS | builds rhizodem | builds LAMMPS | "
             + ("KE/particle end rhizodem [J] | " if have_rke else "")
             + "KE/particle end LAMMPS [J] | scale [J] |")
    L.append("|---|---|---|---|---|---|---|---|---|" + ("---|" if have_rke else ""))

    def es(xs):
        return ", ".join("%.2e" % x for x in xs if x is not None) or "–"
    for case in ("static", "sediment"):
        for n in sizes:
            c = R["checks"][str(n)].get(case)
            if not c:
                continue
            L.append(f"| {case} | {n} | {fmt(c['z_start'], 3)} | {fmt_list(c['z_end_rhizodem'], 3)} | "
                     f"{fmt_list(c['z_end_lammps'], 3)} | {fmt_list(c['builds_rhizodem'], 0)} | "
                     f"{fmt_list(c['builds_lammps'], 0)} | "
                     + (f"{es(c.get('ke_end_rhizodem_per_particle', []))} | " if have_rke else "")
                     + f"{es(c['ke_end_lammps_per_particle'])} | {c['ke_scale']:.2e} |")
    L.append("")
    L.append(same_work_table(R.get("same_work") or []))
    if R["effects"]:
        L.append("## Cost of effects (rhizodem alone, settled bed)\n")
        L.append("Each variant runs the same settled bed (positions of `bedN.data` given as a lattice "
                 "file, so that the variant's scene applies; zero velocities and spring history), "
                 "same δt and steps; medians of the reps, interleaved.\n")
        L.append("| N | steps | variant | effects | median s | ns/particle-step | forces s | Z end | builds |")
        L.append("|---|---|---|---|---|---|---|---|---|")
        for n, e in R["effects"].items():
            for name, fn, _ in effect_variants:
                v = e[name]
                zs = [2.0 * c / int(n) for c in v["contacts_end"]]
                L.append(f"| {n} | {e['steps']} | {name} | {v['effects']} | {fmt(v['seconds'], 3)} | "
                         f"{fmt(v['ns_per_particle_step'], 1)} | {fmt(v['forces_s'], 3)} | "
                         f"{fmt_list(zs, 2)} | {fmt_list(v['builds'], 0)} |")
        L.append("")
        for n, e in R["effects"].items():
            zf = median([2.0 * c / int(n) for c in e["full"]["contacts_end"]])
            for name, fn, _ in effect_variants[1:]:
                z = median([2.0 * c / int(n) for c in e[name]["contacts_end"]])
                if zf > 0 and abs(z - zf) > 0.1 * zf:
                    L.append(f"Note (N={n}): with *{name}* the settled bed is not at rest (Z ends at "
                             f"{z:.2f} instead of {zf:.2f}, {fmt_list(e[name]['builds'], 0)} neighbor "
                             f"builds): the bed was settled with friction and damping, so the ratio "
                             f"also contains that change of work.\n")
        L.append("| N | friction on/off | damping on/off | cohesion on/off |")
        L.append("|---|---|---|---|")
        for n, e in R["effects"].items():
            r = e["ratios"]
            L.append(f"| {n} | {fmt(r['friction_on_over_off'])} | {fmt(r['damping_on_over_off'])} | "
                     f"{fmt(r['cohesion_on_over_off'])} |")
        L.append("\n(time with the effect ÷ time without; baseline = elastic+damping+friction+gravity, "
                 "cohesion f_c = 2⟨m⟩g.)\n")
    if R.get("control"):
        L.append("## Control: why the cost per particle grows with N (rhizodem)\n")
        L.append("The large bed is timed against a bed of the same N made of mirrored copies of the "
                 "smallest bed, placed side by side. It has the same memory footprint, the same "
                 "kind of contacts and about the same contacts per particle, but only the smallest "
                 "bed's contacts, repeated. All three (real bed, copies, small bed) are read as lattice "
                 "files (zero velocities, no spring history), with the same δt; medians of the reps, "
                 "interleaved.\n")
        L.append("| N | steps | real bed ns/particle-step (forces) | copies of the small bed ns/particle-step (forces) | "
                 "small bed itself ns/particle-step (forces) | contacts real / copies |")
        L.append("|---|---|---|---|---|---|")
        for n, c in R["control"].items():
            L.append(f"| {n} | {c['steps']} | {fmt(c['bed_ns'], 1)} ({fmt(c['bed_forces_ns'], 1)}) | "
                     f"{fmt(c['tiled_ns'], 1)} ({fmt(c['tiled_forces_ns'], 1)}), {c['copies']} × N={c['from_n']} | "
                     f"{fmt(c['small_ns'], 1)} ({fmt(c.get('small_forces_ns'), 1)}), N={c['from_n']}, {c.get('small_steps', '?')} steps | "
                     f"{int(median(c['bed_contacts']))} / {int(median(c['tiled_contacts']))} |")
        L.append("")
        for n, c in R["control"].items():
            L.append(f"N={n}: the copies cost {fmt(c['tiled_ns'] / c['small_ns'])}× the small bed "
                     f"per particle-step (the larger data) and the real bed "
                     f"{fmt(c['bed_ns'] / c['tiled_ns'])}× the copies (its own contacts: "
                     f"{int(median(c['bed_contacts']))} against {int(median(c['tiled_contacts']))} "
                     f"touching pairs at the end); timed size by size, so a few per cent are the "
                     f"machine's noise.\n")
    if R.get("root_vs"):
        L.append(root_vs_section(R["root_vs"]))
    L.append("## Result\n")
    L.append("```")
    L += resultLines(R)
    L.append("```")
    L.append("")
    return "\n".join(L)
