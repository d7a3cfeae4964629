"""`estimate -o` in each format, read back by the parsers other tools use
(json, PyYAML, an XML parser for URDF, libconfig's syntax for ODAS): every
format holds the same positions as the CSV."""
import json
import os
import re
import subprocess
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest
import yaml

CLI = os.environ["BODYSCHEMA_CLI"]
PYRAMIC = os.path.join(os.environ["BODYSCHEMA_SOURCE_DIR"], "examples", "pyramic")


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("formats")
    files = {}
    for name in ["p.csv", "p.json", "p.yaml", "p.urdf", "odas.cfg"]:
        files[name] = folder / name
        subprocess.run([CLI, "estimate", os.path.join(PYRAMIC, "arrivals.csv"), "--format",
                        "arrivals", "--model", "far-field", "--speed", "345.08736", "--dim", "3",
                        "-o", str(files[name])], check=True, capture_output=True)
    return files


def csv_positions(path):
    with open(path) as f:
        rows = [line.strip().split(",") for line in f.readlines()[1:]]
    return [r[0] for r in rows], np.array([[float(v) for v in r[1:]] for r in rows])


def test_json_holds_the_csv_positions_with_units(outputs):
    names, positions = csv_positions(outputs["p.csv"])
    document = json.loads(outputs["p.json"].read_text())
    assert document["units"] == "m" and document["metres"] is True
    assert document["dimensions"] == 3
    assert [s["name"] for s in document["sensors"]] == names
    assert np.array_equal(np.array([s["position"] for s in document["sensors"]]), positions)


def test_yaml_holds_the_csv_positions(outputs):
    names, positions = csv_positions(outputs["p.csv"])
    document = yaml.safe_load(outputs["p.yaml"].read_text())
    assert document["metres"] is True
    assert [s["name"] for s in document["sensors"]] == names
    assert np.array_equal(np.array([s["position"] for s in document["sensors"]]), positions)


def test_urdf_fixes_one_link_per_sensor_to_the_parent(outputs):
    names, positions = csv_positions(outputs["p.csv"])
    robot = ElementTree.parse(outputs["p.urdf"]).getroot()
    assert robot.tag == "robot"
    links = [link.get("name") for link in robot.findall("link")]
    assert links == ["base_link"] + names
    joints = robot.findall("joint")
    assert [j.find("child").get("link") for j in joints] == names
    assert all(j.get("type") == "fixed" and j.find("parent").get("link") == "base_link"
               for j in joints)
    xyz = np.array([[float(v) for v in j.find("origin").get("xyz").split()] for j in joints])
    assert np.array_equal(xyz, positions)


def test_odas_mics_block_lists_every_microphone(outputs):
    _, positions = csv_positions(outputs["p.csv"])
    text = outputs["odas.cfg"].read_text()
    assert re.search(r"^mics = \($", text, re.M) and text.rstrip().endswith(");")
    mu = re.findall(r"mu = \( ([^)]*) \);", text)
    assert np.array_equal(np.array([[float(v) for v in m.split(",")] for m in mu]), positions)
    # libconfig lists: entries separated by commas, none after the last
    assert text.count("},\n") == len(mu) - 1
