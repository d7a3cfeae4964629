#!/usr/bin/python3
"""Converts the Pyramic data set's TDOAs and calibrated positions into the
CSV files bodyschema reads: arrivals.csv (one row per far-field source, the
arrival time of each microphone relative to microphone 0, in seconds) and
calibrated.csv (the calibrated positions, metres).

The data: the Pyramic Dataset by Robin Scheibler et al. (EPFL LCAV),
DOI 10.5281/zenodo.1209563, CC-BY 4.0; see README.md here.

Usage: convert.py PYRAMIC_DIR OUT_DIR   (PYRAMIC_DIR holds pyramic_tdoa.json
and calibrated_locations.json). Standard library only.
"""
import json
import sys


def write_positions(path, what, names, positions, axes):
    with open(path, "w") as f:
        f.write(f"# {what} (m), Pyramic Dataset, Scheibler et al., "
                "DOI 10.5281/zenodo.1209563, CC-BY 4.0\n")
        f.write("sensor," + ",".join(axes) + "\n")
        for name, position in zip(names, positions):
            f.write(name + "," + ",".join(repr(v) for v in position[: len(axes)]) + "\n")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    source, out = sys.argv[1], sys.argv[2]
    with open(f"{source}/pyramic_tdoa.json") as f:
        tdoa = json.load(f)
    with open(f"{source}/calibrated_locations.json") as f:
        calibrated = json.load(f)
    delays = tdoa["delays"]  # [47 microphones][180 angles][3 loudspeakers], seconds
    reference = tdoa["mic_ref"]
    mics = len(delays) + 1
    names = [f"mic{k}" for k in range(mics)]
    speakers = {v: k for k, v in calibrated["speakers_numbering"].items()}
    with open(f"{out}/arrivals.csv", "w") as f:
        f.write("# Pyramic 48-microphone array: arrival time of each microphone relative to "
                f"mic{reference} (s),\n# one row per far-field source (turntable angle, "
                "loudspeaker). Pyramic Dataset, Scheibler et al.,\n"
                "# DOI 10.5281/zenodo.1209563, CC-BY 4.0. Made by convert.py.\n")
        f.write("event," + ",".join(names) + "\n")
        for angle in range(len(delays[0])):
            for speaker in range(len(delays[0][0])):
                others = iter(delays[m][angle][speaker] for m in range(len(delays)))
                row = [0.0 if k == reference else next(others) for k in range(mics)]
                f.write(f"az{2 * angle:03d}_{speakers[speaker]},"
                        + ",".join(repr(v) for v in row) + "\n")
    write_positions(f"{out}/calibrated.csv", "calibrated microphone positions", names,
                    calibrated["microphones"], "xyz")
    write_positions(f"{out}/calibrated_xy.csv", "the calibrated positions' horizontal projection",
                    names, calibrated["microphones"], "xy")
    print(f"wrote {out}/arrivals.csv, calibrated.csv and calibrated_xy.csv")


if __name__ == "__main__":
    main()
