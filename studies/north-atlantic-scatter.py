"""Writes north-atlantic-scatter.csv: a joint Hs-Tp probability table of the North Atlantic
for `cargo xtask operability`, derived from the published sea-state table.

Sources
- Probability of each sea state (annual, North Atlantic): Bales, Lee & Voelker (1981),
  Standardized wave and wind environments for NATO operational areas, DTNSRDC/SP-1091-01,
  as reproduced in Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control (the
  table in north-atlantic-sea-states.csv).
- Each sea state's significant-wave-height band (the sea state code) and its modal-period
  range, whose ends are the 5th and 95th percentiles of the peak period within the band,
  with the most probable peak period: Bales (1983), "Open ocean annual sea state
  occurrences for the North Atlantic", as tabulated by Fossen (same handbook).

Derivation (the assumptions are this file's, not the sources')
- Hs is uniform within each band (the published mean Hs is the band's midpoint for every
  sea state used), split into two sub-bands at their centres.
- Tp given the sea state is log-normal through the published 5th and 95th percentiles;
  1 s bins centred on whole seconds; bins holding less than 1e-5 of the year are dropped
  and the rest scaled so that each sea state keeps its published probability.
- Sea states 0-1 (0.70 %) are calm and count as usable; above 8 (0.05 %) as unusable: the
  study file says so ([tool.operability] usable_not_run, unusable_not_run).
- wave.amplitude = Hs/2 is the plant's input for the sea at its own intensity.

Replace the CSV with a site's measured diagram (same columns); `python3
studies/north-atlantic-scatter.py --check` compares the file with this derivation.
"""

import math
import sys
from pathlib import Path

# sea state, probability, Hs band [m], Tp 5th and 95th percentiles [s], most probable Tp [s]
SEA_STATES = [
    (2, 0.0680, (0.10, 0.50), (3.3, 12.8), 7.5),
    (3, 0.2370, (0.50, 1.25), (5.0, 14.8), 7.5),
    (4, 0.2780, (1.25, 2.50), (6.1, 15.2), 8.8),
    (5, 0.2064, (2.50, 4.00), (8.3, 15.5), 9.7),
    (6, 0.1315, (4.00, 6.00), (9.8, 16.2), 12.4),
    (7, 0.0605, (6.00, 9.00), (11.8, 18.5), 15.0),
    (8, 0.0111, (9.00, 14.00), (14.2, 18.6), 16.4),
]
Z95 = 1.6448536269514722  # the standard normal's 95th percentile
FLOOR = 1e-5


def lognormal_cdf(t, mu, s):
    return 0.5 * (1.0 + math.erf((math.log(t) - mu) / (s * math.sqrt(2.0))))


def rows():
    out = []
    for ss, p, (h0, h1), (t5, t95), _ in SEA_STATES:
        mu = 0.5 * (math.log(t5) + math.log(t95))
        s = (math.log(t95) - math.log(t5)) / (2.0 * Z95)
        bins = []
        for tp in range(2, 31):
            q = lognormal_cdf(tp + 0.5, mu, s) - lognormal_cdf(tp - 0.5, mu, s)
            bins.append((tp, q))
        hs = [h0 + 0.25 * (h1 - h0), h0 + 0.75 * (h1 - h0)]
        kept = [(tp, q) for tp, q in bins if p * q / len(hs) >= FLOOR]
        total = sum(q for _, q in kept)
        for h in hs:
            for tp, q in kept:
                h = round(h, 4)
                out.append((ss, h, float(tp), h / 2.0, p * q / total / len(hs)))
    return out


def text():
    lines = ["sea_state,wave.Hs,wave.Tp,wave.amplitude,probability"]
    for ss, h, tp, a, q in rows():
        lines.append(f"{ss},{h},{tp},{a},{q:.8f}")
    return "\n".join(lines) + "\n"


def modes():
    """Per sea state: the most probable Tp of the derived distribution and the published one."""
    out = []
    for ss, _, _, (t5, t95), most in SEA_STATES:
        mu = 0.5 * (math.log(t5) + math.log(t95))
        s = (math.log(t95) - math.log(t5)) / (2.0 * Z95)
        out.append((ss, math.exp(mu - s * s), most))
    return out


if __name__ == "__main__":
    path = Path(__file__).with_name("north-atlantic-scatter.csv")
    if "--check" in sys.argv:
        sys.exit(0 if path.read_text() == text() else f"{path} differs from its derivation")
    path.write_text(text())
    for ss, m, most in modes():
        print(f"sea state {ss}: derived most probable Tp {m:.1f} s, published {most} s")
    print(f"wrote {path}: {len(rows())} cells")
