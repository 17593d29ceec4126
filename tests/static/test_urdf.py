"""config/ornithopter.urdf: a consistent joint tree with the contract's frames, the
configuration's dimensions, and the kinematics of docs/model.md "Wing geometry"."""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET

import pytest

from contract import JOINT_STATE_NAMES, SIDES, WING_FRAMES

#: Float comparisons of numbers written in the file or composed from a few rotations:
#: the URDF carries up to 17 significant digits and the chain below is a handful of
#: products of O(1) numbers, so 1e-12 m is ~1e4 ulp at 0.5 m: tight, and not flaky.
TOL = 1e-12


def _vec(text: str | None, n: int = 3) -> tuple[float, ...]:
    values = tuple(float(v) for v in (text or " ".join(["0"] * n)).split())
    assert len(values) == n, text
    return values


@pytest.fixture(scope="module")
def urdf(repo):
    return ET.parse(repo / "config" / "ornithopter.urdf").getroot()


@pytest.fixture(scope="module")
def joints(urdf):
    return {j.get("name"): j for j in urdf.findall("joint")}


@pytest.fixture(scope="module")
def links(urdf):
    return {link.get("name"): link for link in urdf.findall("link")}


def test_robot_element(urdf):
    """The document is a URDF robot named `ornithopter`."""
    assert urdf.tag == "robot"
    assert urdf.get("name") == "ornithopter"


def test_names_are_the_contract_frames(links, joints):
    """Links are base_link and {side}_inner/_outer; joints {side}_root_joint/_mid_joint,
    exactly (robot_state_publisher and the motor nodes' /tf use these names)."""
    assert set(links) == {"base_link", *WING_FRAMES}
    assert set(joints) == {joint for _, joint in WING_FRAMES.values()}


def test_joint_names_match_the_joint_states(joints):
    """Every moving URDF joint is named in its side's /{side}/wing/joint_states, so
    robot_state_publisher or a joint-state GUI drive it; the only published name the URDF
    does not have is the crank (a drivetrain coordinate, not a link of the airframe)."""
    published = {name for names in JOINT_STATE_NAMES.values() for name in names}
    moving = {name for name, j in joints.items() if j.get("type") != "fixed"}
    assert moving <= published
    assert published - moving == {f"{side}_crank_joint" for side in SIDES}


def test_motor_node_publishes_these_joint_names_and_frames(repo):
    """The motor node's JointState names and TF frames (nodes/ros/src/convert.rs, the
    frames defined in msgs/src/bonds.rs) are the ones above: `{side}_{root,mid,crank}_joint`
    in that order, child frames `{side}_inner` and `{side}_outer`, body frame base_link
    under odom. Read from the Rust source, so a rename on either side fails here."""
    src = (repo / "nodes" / "ros" / "src" / "convert.rs").read_text()
    body = re.search(r"pub fn joint_names\(side: Side\)[^{]*\{(.*?)\n\}", src, re.S).group(1)
    pieces = re.findall(r'"(\w+)"', re.search(r"\[([^\]]*)\]", body).group(1))
    pattern = re.search(r'format!\("\{\}_\{j\}(\w*)"', body).group(1)
    for side in SIDES:
        assert [f"{side}_{p}{pattern}" for p in pieces] == JOINT_STATE_NAMES[side]
    assert 'format!("{}_inner", side.name())' in src
    assert 'format!("{}_outer", side.name())' in src
    assert re.search(r"pub use ornithopter_msgs::\{BODY_FRAME, ODOM_FRAME\};", src)
    bonds = (repo / "msgs" / "src" / "bonds.rs").read_text()
    assert re.search(r'pub const BODY_FRAME: &str = "base_link";', bonds)
    assert re.search(r'pub const ODOM_FRAME: &str = "odom";', bonds)


def test_joint_tree_is_one_tree_rooted_at_base_link(links, joints):
    """Every joint connects existing links; every link but the root is the child of exactly
    one joint; the only root is base_link and every link is reachable from it (a tree)."""
    children: dict[str, list[str]] = {name: [] for name in links}
    parent_of: dict[str, str] = {}
    for name, joint in joints.items():
        parent = joint.find("parent").get("link")
        child = joint.find("child").get("link")
        assert parent in links, f"{name}: unknown parent link {parent}"
        assert child in links, f"{name}: unknown child link {child}"
        assert child not in parent_of, f"{child} has two parent joints"
        parent_of[child] = parent
        children[parent].append(child)
    roots = [name for name in links if name not in parent_of]
    assert roots == ["base_link"]
    reached, stack = set(), ["base_link"]
    while stack:
        link = stack.pop()
        assert link not in reached, f"cycle through {link}"
        reached.add(link)
        stack.extend(children[link])
    assert reached == set(links)


def test_joints_connect_the_contract_frames(joints):
    """{side}_root_joint: base_link -> {side}_inner; {side}_mid_joint: {side}_inner ->
    {side}_outer; all revolute, with an axis and complete limits (lower < upper)."""
    for child, (parent, name) in WING_FRAMES.items():
        joint = joints[name]
        assert joint.get("type") == "revolute", name
        assert joint.find("parent").get("link") == parent, name
        assert joint.find("child").get("link") == child, name
        assert joint.find("axis") is not None, f"{name} has no axis"
        limit = joint.find("limit")
        assert limit is not None, f"{name} has no limit (required for revolute)"
        lower, upper = float(limit.get("lower")), float(limit.get("upper"))
        assert lower < upper, name
        assert float(limit.get("effort")) > 0 and float(limit.get("velocity")) > 0, name


def test_axes_make_up_positive_on_both_sides(joints):
    """Both joints of the left wing turn about +x, of the right wing about -x (the bond
    angles are up-positive on both sides)."""
    for side, sign in zip(SIDES, (1.0, -1.0)):
        for joint in ("root_joint", "mid_joint"):
            assert _vec(joints[f"{side}_{joint}"].find("axis").get("xyz")) == (sign, 0.0, 0.0)


def test_origins_are_the_configured_hinges(joints, params):
    """Root hinge at (d, ±root_offset, 0) in base_link; mid hinge at (0, ±L1, 0) in the
    inner frame; no rotation at zero angle (every frame parallel to base_link)."""
    wing = params["wing"]
    d = wing["leading_edge_ahead_of_cg_m"]
    for side, sign in zip(SIDES, (1.0, -1.0)):
        root = joints[f"{side}_root_joint"].find("origin")
        mid = joints[f"{side}_mid_joint"].find("origin")
        assert _vec(root.get("xyz")) == pytest.approx(
            (d, sign * wing["root_offset_m"], 0.0), abs=TOL)
        assert _vec(mid.get("xyz")) == pytest.approx(
            (0.0, sign * wing["inner_length_m"], 0.0), abs=TOL)
        assert _vec(root.get("rpy")) == (0.0, 0.0, 0.0)
        assert _vec(mid.get("rpy")) == (0.0, 0.0, 0.0)


def _boxes(link):
    """(centre xyz, size xyz) of every box visual of a link."""
    out = []
    for visual in link.findall("visual"):
        box = visual.find("geometry/box")
        assert box is not None, f"{link.get('name')}: only box visuals are used"
        origin = visual.find("origin")
        assert _vec(origin.get("rpy")) == (0.0, 0.0, 0.0)
        out.append((_vec(origin.get("xyz")), _vec(box.get("size"))))
    return out


def test_wing_visuals_are_the_configured_planform(links, params):
    """Each section is drawn from its leading edge (x = 0 of its frame) aft by its chord
    and spans outboard from its hinge: the inner section one box of chord inner_chord_m
    over [0, L1]; the outer section five boxes tiling [0, L2] with outer_chords_m root to
    tip. The right wing is the mirror (y -> -y) of the left."""
    wing = params["wing"]
    l1, l2 = wing["inner_length_m"], wing["outer_length_m"]
    expected = {
        "inner": [(wing["inner_chord_m"], 0.0, l1)],
        "outer": [(c, i * l2 / 5, (i + 1) * l2 / 5) for i, c in enumerate(wing["outer_chords_m"])],
    }
    for side, sign in zip(SIDES, (1.0, -1.0)):
        for section, pieces in expected.items():
            boxes = sorted(_boxes(links[f"{side}_{section}"]), key=lambda b: abs(b[0][1]))
            assert len(boxes) == len(pieces), f"{side}_{section}"
            for (centre, size), (chord, y0, y1) in zip(boxes, pieces):
                x_leading = centre[0] + size[0] / 2
                x_trailing = centre[0] - size[0] / 2
                y_in, y_out = sorted(
                    (sign * (centre[1] - size[1] / 2), sign * (centre[1] + size[1] / 2)))
                assert x_leading == pytest.approx(0.0, abs=TOL)
                assert x_trailing == pytest.approx(-chord, abs=TOL)
                assert (y_in, y_out) == pytest.approx((y0, y1), abs=TOL)
                assert centre[2] == 0.0


def test_tail_visual_is_the_configured_tail(links, params):
    """The thin plate of base_link (thickness < 1 cm) is the tail: centred tail.arm_m
    behind the CG with area tail.area_m2."""
    tail = params["tail"]
    plates = [(c, s) for c, s in _boxes(links["base_link"]) if s[2] < 0.01]
    assert len(plates) == 1
    centre, size = plates[0]
    assert centre == pytest.approx((-tail["arm_m"], 0.0, 0.0), abs=TOL)
    assert size[0] * size[1] == pytest.approx(tail["area_m2"], abs=TOL)


# -- forward kinematics ------------------------------------------------------------------

def _rot(axis, angle):
    """Rotation matrix about a unit axis (Rodrigues)."""
    x, y, z = axis
    c, s, v = math.cos(angle), math.sin(angle), 1.0 - math.cos(angle)
    return (
        (c + x * x * v, x * y * v - z * s, x * z * v + y * s),
        (y * x * v + z * s, c + y * y * v, y * z * v - x * s),
        (z * x * v - y * s, z * y * v + x * s, c + z * z * v),
    )


def _apply(m, p):
    return tuple(sum(m[i][k] * p[k] for k in range(3)) for i in range(3))


def _add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def _joint_frame(joint, angle):
    """(rotation, translation) of a URDF joint at `angle`: p_parent = o + R(axis, q) p."""
    return _rot(_vec(joint.find("axis").get("xyz")), angle), _vec(joint.find("origin").get("xyz"))


@pytest.mark.parametrize("gamma1, gamma2", [
    (0.0, 0.0), (0.3, 0.0), (-0.4, 0.2), (0.5236, -0.5236), (1.2, 1.9), (-1.0, -2.5),
])
def test_chain_is_model_kinematics(joints, params, gamma1, gamma2):
    """robot_state_publisher's chain equals the kinematics of docs/model.md "Wing geometry" (eq 38-41): with the
    root hinge at r0 = (d, ±root_offset, 0), the outer leading edge at span s sits at
    r0 + L1·ê(γ1) + s·ê(γ1+γ2), where ê(θ) = (0, ±cos θ, sin θ) is the spanwise outboard
    unit vector turned up by θ (± for left / right). Composing the URDF transforms
    base_link <- inner <- outer for the point (0, ±s, 0) of the outer frame must give the
    same position, for both signs of both angles; in particular a positive γ1 lifts both
    tips (z > 0 for γ2 = 0)."""
    wing = params["wing"]
    d, y0 = wing["leading_edge_ahead_of_cg_m"], wing["root_offset_m"]
    l1, l2 = wing["inner_length_m"], wing["outer_length_m"]
    for side, sign in zip(SIDES, (1.0, -1.0)):
        r_root, o_root = _joint_frame(joints[f"{side}_root_joint"], gamma1)
        r_mid, o_mid = _joint_frame(joints[f"{side}_mid_joint"], gamma2)
        for s in (0.0, 0.5 * l2, l2):
            in_outer = (0.0, sign * s, 0.0)
            urdf_point = _add(o_root, _apply(r_root, _add(o_mid, _apply(r_mid, in_outer))))

            def e_hat(theta):
                return (0.0, sign * math.cos(theta), math.sin(theta))

            model = _add((d, sign * y0, 0.0), _add(
                tuple(l1 * c for c in e_hat(gamma1)),
                tuple(s * c for c in e_hat(gamma1 + gamma2))))
            assert urdf_point == pytest.approx(model, abs=TOL), (side, s)
        if gamma1 > 0 and gamma2 == 0:
            tip = _add(o_root, _apply(r_root, _add(o_mid, (0.0, sign * l2, 0.0))))
            assert tip[2] > 0, f"{side} tip not up for gamma1 > 0"


def test_limits_cover_the_configured_motion(joints, params):
    """Harmonic kinematics: |γ1| ≤ A1, |γ2| ≤ |fold| + A2, |γ̇i| ≤ Ai·2πf. The joint
    limits (which nothing enforces, but a joint-state GUI would) must not cut the motion
    the shipped configuration flaps."""
    kin = params["kinematics"]
    a1 = math.radians(kin["amplitude_inner_deg"])
    a2 = math.radians(kin["amplitude_outer_deg"])
    fold = math.radians(kin["fold_deg"])
    rate = max(a1, a2) * 2 * math.pi * kin["frequency_hz"]
    for side in SIDES:
        root = joints[f"{side}_root_joint"].find("limit")
        mid = joints[f"{side}_mid_joint"].find("limit")
        assert float(root.get("lower")) < -a1 and float(root.get("upper")) > a1
        assert float(mid.get("lower")) < fold - a2 and float(mid.get("upper")) > fold + a2
        for limit in (root, mid):
            assert float(limit.get("velocity")) > rate
