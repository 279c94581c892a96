"""The package is right for colcon/ament users and for pip users."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET


def test_package_xml_is_format_3_ament_python(repo_root):
    root = ET.parse(repo_root / "package.xml").getroot()
    assert root.get("format") == "3"
    assert root.findtext("name") == "nl2ltl_ros"
    assert root.find("export/build_type").text == "ament_python"
    deps = {e.text for e in root.findall("exec_depend")}
    assert {"rclpy", "std_msgs", "nav_msgs", "geometry_msgs", "visualization_msgs"} <= deps
    assert "python3-pytest" in {e.text for e in root.findall("test_depend")}


def test_setup_installs_marker_configs_and_scripts(repo_root):
    text = (repo_root / "setup.py").read_text()
    assert "resource/{PACKAGE}" in text and 'tree("config")' in text and 'tree("msg_schemas")' in text
    for script in ("nl2ltl-ros", "translator_node", "planner_node"):
        assert f"{script} = " in text
    cfg = (repo_root / "setup.cfg").read_text()
    assert "install_scripts=$base/lib/nl2ltl_ros" in cfg
    assert (repo_root / "resource" / "nl2ltl_ros").is_file()


def test_every_config_file_is_installed(repo_root):
    import importlib.util

    spec = importlib.util.spec_from_file_location("_setup_tree", repo_root / "setup.py")
    src = (repo_root / "setup.py").read_text().split("setup(\n")[0]
    ns: dict = {"__file__": str(repo_root / "setup.py")}
    exec(compile(src, "setup.py", "exec"), ns)  # only the helper definitions, not setup()
    installed = {f for _, files in ns["tree"]("config") for f in files}
    on_disk = {str(p.relative_to(repo_root)) for p in (repo_root / "config").rglob("*") if p.is_file()}
    assert installed == on_disk and spec is not None


def test_test_runs_are_isolated_on_loopback():
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert 1 <= int(os.environ["ROS_DOMAIN_ID"]) <= 100
