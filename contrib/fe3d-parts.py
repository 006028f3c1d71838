#!/usr/bin/env python3
"""Where the mechanics body's error is: read the per-point table of
`gearscope fe3d --fit-width --parts-table --body-model torsion --input
tests/data/fe3d` (stdin or the first argument) and print, per cached 3-D FE
gear, PEM/FE - 1 of the tooth and of the body (tip and root points), of the
sum (lowest and highest), and the FE's tooth width in whole depths at the
tip and the root (the PEM's tooth compliance per unit width over the
root-clamped FE's). The torsion body's widths are recomputed from
load_width::TORSION_FIT's coefficients and checked against the table's own
body column, so a formula to try can be put in `body` and compared.
docs/model.md §11 ("Where the error is") quotes its output.
"""
import csv
import math
import sys

# load_width::TORSION_FIT
TF = dict(per_depth=1.14, per_ellipse=0.464, root_rate=3.25, decay_modules=4.11,
          saturation_modules=3.76, root_shift=1.35, bore_rate=0.0203)



def string_width(ell, b, z):
    p, q = z / ell, (b - z) / ell
    return ell * 2 * (1 - math.exp(-2 * (p + q))) / ((1 + math.exp(-2 * p)) * (1 + math.exp(-2 * q)))


def heights(r):
    depth = r['whole_depth_mm']
    return depth, min(max(r['height_mm'], 0.0), depth)


def foundation_width(r):
    m = r['normal_module_mm']
    depth, h = heights(r)
    b_min = 5 * m
    b, scale = (b_min, r['face_width_mm'] / b_min) if r['face_width_mm'] < b_min else (r['face_width_mm'], 1.0)
    z_c = r['axial_position_mm'] * b / r['face_width_mm']
    sat = 1 - math.exp(-(b / (TF['saturation_modules'] * m)) ** 2)
    root = math.exp(-TF['bore_rate'] * (r['bore_radius_mm'] / m) * (1 - h / depth))
    ell = max(TF['decay_modules'] * m * sat * root, 1e-9)
    z = max(min(z_c - TF['root_shift'] * h * r['tan_base_helix'], b), 0.0)
    return min(scale * string_width(ell, b, z), r['tooth_length_mm'])


def torsion_width(r):
    length, b = r['tooth_length_mm'], r['face_width_mm']
    rf, rb = r['root_radius_mm'], r['bore_radius_mm']
    if rb <= 0 or rf <= rb:
        return length
    hf = rf / rb
    i = (hf ** 4 - 1) / 4 - (hf ** 2 - 1) + math.log(hf)
    ell = math.sqrt(rf * rf * max(i, 0) / (2 * (hf ** 2 - 1)))
    _, h = heights(r)
    z = min(max(r['axial_position_mm'] - TF['root_shift'] * h * r['tan_base_helix'], 0), b)
    return min(string_width(ell, b, z) * length / b, length)


def body(r):
    """The torsion body's compliance, µm/N, from the table's parts."""
    f, t = r['foundation_um_mm_per_n'], r['torsion_share']
    return f * (t / torsion_width(r) + (1 - t) / foundation_width(r)) + r['web_per_foundation'] * f


def main():
    src = open(sys.argv[1]) if len(sys.argv) > 1 else sys.stdin
    rows = list(csv.DictReader(src))
    for r in rows:
        for k in r:
            if k not in ('name', 'fitted'):
                r[k] = float(r[k])
    worst = max(abs(body(r) / r['pem_body_um_per_n'] - 1) for r in rows)
    assert worst < 1e-9, f"the table is not the torsion body's ({worst})"
    names = list(dict.fromkeys(r['name'] for r in rows))
    print("# name, fitted, teeth, helix, face/m_n, rim/m_n, nu | tooth tip root | body tip root | "
          "sum lo hi | FE tooth width / H tip root")
    pct = lambda x: f"{100 * x:+6.1f}"
    for n in names:
        rs = [r for r in rows if r['name'] == n]
        r0 = rs[0]
        tooth = [r['pem_tooth_um_per_n'] / r['fe_tooth_um_per_n'] - 1 for r in rs]
        bod = [r['pem_body_um_per_n'] / r['fe_body_um_per_n'] - 1 for r in rs]
        fe = [r['fe_tooth_um_per_n'] + r['fe_body_um_per_n'] for r in rs]
        tot = [(r['pem_tooth_um_per_n'] + r['pem_body_um_per_n']) / f - 1 for r, f in zip(rs, fe)]
        width = [r['tooth_um_mm_per_n'] / r['fe_tooth_um_per_n'] / r['whole_depth_mm'] for r in rs]
        print(f"{n:28s} {r0['fitted'][0]} {r0['teeth']:4.0f} {r0['helix_deg']:3.0f} {r0['face_modules']:5.1f} "
              f"{r0['rim_modules']:5.1f} {r0['poisson']:.2f} |{pct(tooth[0])}{pct(tooth[-1])} |"
              f"{pct(bod[0])}{pct(bod[-1])} |{pct(min(tot))}{pct(max(tot))} | {width[0]:.2f} {width[-1]:.2f}")


if __name__ == '__main__':
    main()
