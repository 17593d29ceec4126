"""Prints the RIHS01 type hash of every interface the suite uses, as Jazzy's own rosidl
generator (rosidl_generator_type_description) computed it: read from the
`share/<pkg>/msg/<Name>.json` files of the installs on $AMENT_PREFIX_PATH (the wheels for the
standard types, tests/docker/build_interfaces.sh's prefix for ornithopter_msgs and
tf2_msgs). Writes msgs/tests/type_hashes.txt, the fixture msgs/tests/type_hash.rs checks
the Rust computation against:

    python3 tests/docker/type_hashes.py > msgs/tests/type_hashes.txt
"""

from __future__ import annotations

import json
import os
import pathlib
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]
STANDARD = [
    "builtin_interfaces/msg/Time", "std_msgs/msg/Header", "std_msgs/msg/Float64",
    "std_msgs/msg/String", "geometry_msgs/msg/Vector3", "geometry_msgs/msg/Point",
    "geometry_msgs/msg/Quaternion", "geometry_msgs/msg/Pose",
    "geometry_msgs/msg/PoseWithCovariance", "geometry_msgs/msg/Twist",
    "geometry_msgs/msg/TwistWithCovariance", "geometry_msgs/msg/Wrench",
    "geometry_msgs/msg/WrenchStamped", "geometry_msgs/msg/Transform",
    "geometry_msgs/msg/TransformStamped", "nav_msgs/msg/Odometry",
    "sensor_msgs/msg/JointState", "rosgraph_msgs/msg/Clock", "tf2_msgs/msg/TFMessage",
]


def type_names() -> list[str]:
    ours = sorted(f"ornithopter_msgs/msg/{p.stem}" for p in (REPO / "msgs" / "msg").glob("*.msg"))
    return sorted(STANDARD + ours)


def jazzy_hash(type_name: str) -> str:
    """The hash in the generator's JSON of `type_name`, first prefix on AMENT_PREFIX_PATH
    that has it."""
    pkg, kind, name = type_name.split("/")
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        path = pathlib.Path(prefix) / "share" / pkg / kind / f"{name}.json"
        if path.is_file():
            data = json.loads(path.read_text())
            return next(h["hash_string"] for h in data["type_hashes"]
                        if h["type_name"] == type_name)
    raise FileNotFoundError(f"no {pkg}/{kind}/{name}.json on AMENT_PREFIX_PATH")


def main() -> int:
    print("# RIHS01 hashes computed by ROS 2 Jazzy's rosidl_generator_type_description 4.6.6")
    print("# (tests/docker/type_hashes.py); checked by msgs/tests/type_hash.rs.")
    for t in type_names():
        print(f"{t} {jazzy_hash(t)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
