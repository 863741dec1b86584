"""The main job (`make demo`): what the toolkit computes, on the paper's parameter sets."""

from __future__ import annotations

import trackstab_exact as ts


def main() -> None:
    print(f"trackstab_exact {ts.__version__}\n")
    print("Presets (the paper's Sec. 5.2 track and Table 3 cases):")
    for name in ts.TrackParams.preset_names():
        print(f"  {name:6s} {ts.TrackParams.preset(name)}")
    if hasattr(ts, "critical_velocities"):
        for name in ts.TrackParams.preset_names():
            print(f"\nCritical velocities of a moving force, {name}:")
            print(ts.critical_velocities(ts.TrackParams.preset(name), digits=20))
    else:
        P = ts.TrackParams.preset("track")
        c = ts.polynomials.d3st(ts.GaussianRational(1), *P.as_tuple())
        print("\nTrack preset, steady-state determinant d3st(p; α = 1) (exact coefficients of p^k):")
        for k, ck in enumerate(c):
            print(f"  p^{k}: {ck}")


if __name__ == "__main__":
    main()
