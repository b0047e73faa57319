//! Hostile robot descriptions, TOML and URDF, given to the commands that read them (`list`, `inspect`, `eval`,
//! `gen`, `params`, `graph`) as a careless user writes them: typos in keys, wrong types, missing tables, impossible
//! masses and inertias, numbers that are not finite or overflow, arrays of the wrong length, reserved symbol names,
//! broken URDF chains and XML, huge chains and huge states. Each error must name the place; some odd but correct
//! inputs (CRLF, a byte-order mark, comments, meshes and Gazebo tags) must be accepted.

mod hostile;
use hostile::{Case, TWO_LINK, run_all};

/// A small valid URDF: two revolute joints `shoulder` and `elbow` moving links `l1` and `l2` from `base`.
const ARM: &str = r#"<?xml version="1.0"?>
<robot name="arm2">
  <link name="base"/>
  <link name="l1">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <link name="l2">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="3" effort="50"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="3" effort="50"/>
  </joint>
</robot>
"#;

/// `text` with the first `from` replaced by `to` (which must be there: a case that changes nothing tests nothing).
fn with(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "`{from}` is not in the text");
    text.replacen(from, to, 1)
}

fn toml(from: &str, to: &str) -> String {
    with(TWO_LINK, from, to)
}

fn urdf(from: &str, to: &str) -> String {
    with(ARM, from, to)
}

/// The inertial data of `l2` in [`ARM`], and that of a placeholder link with none.
const MASSIVE_L2: &str = r#"<mass value="1.0"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>"#;
const MASSLESS_L2: &str = r#"<mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#;

/// `eval` of a two-joint robot at a small state.
const EVAL2: [&str; 6] = ["--q", "0.1,0.2", "--qd", "0.3,-0.1", "--qdd", "0,1"];

fn eval_args<'a>(path: &'a str, state: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["eval", path];
    args.extend_from_slice(state);
    args
}

/// A general chain of `n` revolute joints (twists not multiples of π/2) as TOML.
fn toml_chain(n: usize) -> String {
    let mut text = format!("name = \"chain{n}\"\nconvention = \"standard\"\n");
    for _ in 0..n {
        text.push_str(
            "\n[[joint]]\ntype = \"revolute\"\na = 0.3\nalpha = 0.7\nd = 0.1\n\n[joint.link]\nmass = 1.0\n\
             com = [-0.1, 0.01, 0.02]\ninertia = { about = \"com\", xx = 0.01, yy = 0.02, zz = 0.025, xy = 0.001 }\n",
        );
    }
    text
}

/// A general chain of `n` revolute joints as URDF.
fn urdf_chain(n: usize) -> String {
    let mut text = format!("<robot name=\"uchain{n}\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        text.push_str(&format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"0.1 0.02 0.03\" rpy=\"0.1 0.2 0.3\"/><mass value=\"1\"/>\
             <inertia ixx=\"0.01\" ixy=\"0.001\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.025\"/></inertial></link>\n\
             <joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0.3 0.1 0.05\" rpy=\"0.7 0.1 0.2\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-2\" upper=\"2\" velocity=\"3\" effort=\"10\"/></joint>\n",
            i - 1
        ));
    }
    text.push_str("</robot>\n");
    text
}

fn zeros(n: usize) -> String {
    vec!["0.1"; n].join(",")
}

fn toml_cases() -> Vec<Case> {
    vec![
        Case::new("inspect: a built-in robot in capitals")
            .args(&["inspect", "SCARA"])
            .fails(&["did you mean `scara`?"]),
        Case::new("inspect: a built-in robot by its file name")
            .args(&["inspect", "puma560.toml"])
            .fails(&["no such file", "did you mean `puma560`?"]),
        Case::new("inspect: a built-in robot misspelt")
            .args(&["inspect", "pumma560"])
            .fails(&["did you mean `puma560`?"]),
        Case::new("inspect: a misspelt key")
            .file("r.toml", toml("mass = 2.0", "mas = 2.0"))
            .args(&["inspect", "{dir}/r.toml"])
            .fails(&["r.toml:14:", "mas"]),
        Case::new("params: a mass written as a word")
            .file("r.toml", toml("mass = 1.0", "mass = \"one\""))
            .args(&["params", "{dir}/r.toml"])
            .fails(&["r.toml:27:", "string"]),
        Case::new("gen: a joint without its link table")
            .file("r.toml", toml("[joint.link]\nmass = 1.0", "mass = 1.0"))
            .args(&["gen", "{dir}/r.toml"])
            .fails(&["r.toml:", "link"]),
        Case::new("eval: a negative mass")
            .file("r.toml", toml("mass = 1.0", "mass = -1.0"))
            .args(&eval_args("{dir}/r.toml", &EVAL2))
            .fails(&["r.toml", "joint 2", "link.mass", "-1"]),
        Case::new("graph: an inertia that is not positive definite")
            .file("r.toml", toml("xx = 0.01, yy = 0.05, zz = 0.05", "xx = 0.01, yy = 0.05, zz = 0.05, xy = 0.2"))
            .args(&["graph", "{dir}/r.toml"])
            .fails(&["r.toml", "joint 1", "link.inertia", "negative principal moment"]),
        Case::new("inspect: an unknown convention")
            .file("r.toml", toml("convention = \"standard\"", "convention = \"craig\""))
            .args(&["inspect", "{dir}/r.toml"])
            .fails(&["r.toml:3:", "craig", "modified"]),
        Case::new("params: two joints with one name")
            .file("r.toml", {
                let one = toml("type = \"revolute\"\na = 0.5", "name = \"j\"\ntype = \"revolute\"\na = 0.5");
                with(&one, "type = \"revolute\"\na = 0.4", "name = \"j\"\ntype = \"revolute\"\na = 0.4")
            })
            .args(&["params", "{dir}/r.toml"])
            .fails(&["joint 2", "duplicate joint name"]),
        Case::new("inspect: a file of comments only")
            .file("r.toml", "# a robot, some day\n\n   # nothing yet\n")
            .args(&["inspect", "{dir}/r.toml"])
            .fails(&["r.toml", "name"]),
        Case::new("eval: a 4-entry centre of mass")
            .file("r.toml", toml("com = [-0.25, 0.0, 0.0]", "com = [-0.25, 0.0, 0.0, 1.0]"))
            .args(&eval_args("{dir}/r.toml", &EVAL2))
            .fails(&["joint 1", "link.com", "exactly 3", "got 4"]),
        Case::new("gen: a 2-entry centre of mass")
            .file("r.toml", toml("com = [-0.2, 0.0, 0.0]", "com = [-0.2, 0.0]"))
            .args(&["gen", "{dir}/r.toml"])
            .fails(&["joint 2", "link.com", "exactly 3", "got 2"]),
        Case::new("params: a 4-entry gravity")
            .file("r.toml", toml("gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0, -9.81, 0.0]"))
            .args(&["params", "{dir}/r.toml"])
            .fails(&["field `gravity`", "exactly 3", "got 4"]),
        Case::new("graph: 3 position limits")
            .file("r.toml", toml("position_limits = [-2.5, 2.5]", "position_limits = [-2.5, 2.5, 3.0]"))
            .args(&["graph", "{dir}/r.toml"])
            .fails(&["joint 2", "position_limits", "exactly 2", "got 3"]),
        Case::new("eval: a NaN length")
            .file("r.toml", toml("a = 0.5", "a = nan"))
            .args(&eval_args("{dir}/r.toml", &EVAL2))
            .fails(&["joint 1", "field `a`", "NaN"]),
        Case::new("inspect: an infinite twist")
            .file("r.toml", toml("alpha = 0.0", "alpha = -inf"))
            .args(&["inspect", "{dir}/r.toml"])
            .fails(&["joint 1", "field `alpha`", "inf"]),
        Case::new("eval: a length that overflows")
            .file("r.toml", toml("d = 0.0", "d = 1e400"))
            .args(&eval_args("{dir}/r.toml", &EVAL2))
            .fails(&["r.toml:10:", "overflow"]),
        Case::new("eval: a mass beyond any robot")
            .file("r.toml", toml("mass = 2.0", "mass = 1e300"))
            .args(&eval_args("{dir}/r.toml", &EVAL2))
            .fails(&["joint 1", "link.mass", "1e30"]),
        Case::new("inspect: a length symbol named like a sine")
            .file("r.toml", toml("a = 0.4", "a = { symbol = \"S2\", value = 0.4 }"))
            .args(&["inspect", "{dir}/r.toml"])
            .fails(&["joint 2", "field `a`", "`S2`", "reserved", "sin q2"]),
        Case::new("params: a length symbol named like a mass parameter")
            .file("r.toml", toml("a = 0.5", "a = { symbol = \"M2\", value = 0.5 }"))
            .args(&["params", "{dir}/r.toml"])
            .fails(&["joint 1", "`M2`", "reserved", "standard parameter"]),
        Case::new("gen: a length symbol named pi")
            .file("r.toml", toml("d = 0.0", "d = { symbol = \"pi\", value = 3.0 }"))
            .args(&["gen", "{dir}/r.toml"])
            .fails(&["joint 1", "`pi`", "reserved"]),
        Case::new("graph: a length symbol named like a velocity")
            .file("r.toml", toml("a = 0.4", "a = { symbol = \"qd1\", value = 0.4 }"))
            .args(&["graph", "{dir}/r.toml"])
            .fails(&["joint 2", "`qd1`", "reserved"]),
        Case::new("inspect: a length symbol named like a base parameter")
            .file("r.toml", toml("a = 0.4", "a = { symbol = \"ZZR1\", value = 0.4 }"))
            .args(&["inspect", "{dir}/r.toml"])
            .fails(&["joint 2", "`ZZR1`", "base parameter"]),
        Case::new("gen: the robot is named self")
            .file("r.toml", toml("name = \"two_link\"", "name = \"self\""))
            .args(&["gen", "{dir}/r.toml", "--stats"])
            .fails(&["name = \"self\"", "`Self`", "--type-name"]),
        Case::new("gen: the robot is named self, and --type-name chooses another")
            .file("r.toml", toml("name = \"two_link\"", "name = \"self\""))
            .args(&["gen", "{dir}/r.toml", "--stats", "--type-name", "SelfArm"])
            .succeeds(&["inverse_dynamics"]),
        Case::new("gen: a keyword as --type-name")
            .args(&["gen", "scara", "--type-name", "fn"])
            .fails(&["`fn`", "not a valid Rust type name"]),
        Case::new("inspect: an unknown joint type")
            .file("r.toml", toml("type = \"revolute\"", "type = \"revolve\""))
            .args(&["inspect", "{dir}/r.toml"])
            .fails(&["r.toml:7:", "revolve", "prismatic"]),
        Case::new("params: a centre of mass written as a string")
            .file("r.toml", toml("com = [-0.25, 0.0, 0.0]", "com = \"-0.25, 0, 0\""))
            .args(&["params", "{dir}/r.toml"])
            .fails(&["r.toml:15:"]),
        Case::new("eval: a joint without a type")
            .file("r.toml", toml("type = \"revolute\"\na = 0.4", "a = 0.4"))
            .args(&eval_args("{dir}/r.toml", &EVAL2))
            .fails(&["r.toml:", "missing field `type`"]),
        Case::new("gen: an unknown drive term")
            .file(
                "r.toml",
                toml(
                    "gravity = [0.0, 0.0, -9.81]",
                    "gravity = [0.0, 0.0, -9.81]\ndrive_terms = [\"armature\", \"visous\"]",
                ),
            )
            .args(&["gen", "{dir}/r.toml"])
            .fails(&["drive_terms", "visous"]),
        Case::new("inspect: CRLF line endings work")
            .file("r.toml", TWO_LINK.replace('\n', "\r\n"))
            .args(&["inspect", "{dir}/r.toml"])
            .succeeds(&["two_link", "D11"]),
        Case::new("eval: a UTF-8 byte-order mark works")
            .file("r.toml", format!("\u{feff}{TWO_LINK}"))
            .args(&eval_args("{dir}/r.toml", &EVAL2))
            .succeeds(&["two_link", "tau"]),
        Case::new("params: comments and extra whitespace work")
            .file(
                "r.toml",
                TWO_LINK
                    .replace("mass = 2.0", "   mass   =   2.0     # kg, weighed\n\n# the arm\n")
                    .replace('\n', "  \n"),
            )
            .args(&["params", "{dir}/r.toml", "--json"])
            .succeeds(&["\"base\""]),
        Case::new("inspect: a huge file of comments with a robot in it")
            .file(
                "r.toml",
                format!("{}{TWO_LINK}", "# padding padding padding padding padding padding\n".repeat(100_000)),
            )
            .args(&["inspect", "{dir}/r.toml", "--terms", "gravity"])
            .succeeds(&["two_link"])
            .within(30),
        Case::new("params: --base on a TOML description")
            .file("r.toml", TWO_LINK)
            .args(&["params", "{dir}/r.toml", "--base", "base"])
            .fails(&["--base", "URDF descriptions only"]),
    ]
}

fn urdf_cases() -> Vec<Case> {
    vec![
        Case::new("inspect: a URDF saved as .xml is read as a URDF")
            .file("arm.xml", ARM)
            .args(&["inspect", "{dir}/arm.xml"])
            .succeeds(&["robot: arm2", "degrees of freedom: 2"]),
        Case::new("inspect: a URDF without an extension is read as a URDF")
            .file("arm", ARM)
            .args(&["inspect", "{dir}/arm"])
            .succeeds(&["robot: arm2"]),
        Case::new("inspect: an unexpanded xacro file")
            .file(
                "arm.urdf.xacro",
                urdf(
                    "<robot name=\"arm2\">",
                    "<robot name=\"arm2\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n  \
                     <xacro:property name=\"len\" value=\"0.5\"/>",
                ),
            )
            .args(&["inspect", "{dir}/arm.urdf.xacro"])
            .fails(&["xacro file", "<xacro:property>", "line 3", "expand it first"]),
        Case::new("inspect: a xacro expression in a URDF")
            .file("arm.urdf", urdf("<origin xyz=\"0.5 0 0\"", "<origin xyz=\"${len} 0 0\""))
            .args(&["inspect", "{dir}/arm.urdf"])
            .fails(&["joint \"elbow\"", "${len}", "xacro expression", "line "]),
        Case::new("eval: NaN in a joint origin")
            .file("a.urdf", urdf("<origin xyz=\"0.5 0 0\"", "<origin xyz=\"NaN 0 0\""))
            .args(&eval_args("{dir}/a.urdf", &EVAL2))
            .fails(&["a.urdf", "joint \"elbow\"", "<origin xyz>", "NaN", "line 29"]),
        Case::new("inspect: inf in an inertial origin")
            .file("a.urdf", urdf("<origin xyz=\"0.2 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.2 0 0\" rpy=\"0 inf 0\"/>"))
            .args(&["inspect", "{dir}/a.urdf"])
            .fails(&["link \"l2\"", "<inertial><origin rpy>", "inf", "line 13"]),
        Case::new("gen: a mass that overflows")
            .file("a.urdf", urdf("<mass value=\"2.0\"/>", "<mass value=\"1e400\"/>"))
            .args(&["gen", "{dir}/a.urdf"])
            .fails(&["link \"l1\"", "<inertial><mass value>", "1e400", "line 7"]),
        Case::new("params: NaN in an axis")
            .file("a.urdf", urdf("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 nan 0\"/>"))
            .args(&["params", "{dir}/a.urdf"])
            .fails(&["joint \"elbow\"", "<axis xyz>", "nan"]),
        Case::new("graph: NaN in a limit")
            .file("a.urdf", urdf("<limit lower=\"-2\"", "<limit lower=\"NaN\""))
            .args(&["graph", "{dir}/a.urdf"])
            .fails(&["joint \"shoulder\"", "<limit lower>", "NaN"]),
        Case::new("eval: a damping that is not a number")
            .file("a.urdf", urdf("damping=\"0.1\"", "damping=\"0,1\""))
            .args(&eval_args("{dir}/a.urdf", &EVAL2))
            .fails(&["joint \"shoulder\"", "<dynamics damping>", "not a number"]),
        Case::new("eval: infinite friction")
            .file("a.urdf", urdf("friction=\"0.2\"", "friction=\"inf\""))
            .args(&eval_args("{dir}/a.urdf", &EVAL2))
            .fails(&["joint \"shoulder\"", "<dynamics friction>", "inf"]),
        Case::new("inspect: an inertia entry beyond any robot")
            .file("a.urdf", urdf("ixx=\"0.01\"", "ixx=\"1e308\""))
            .args(&["inspect", "{dir}/a.urdf"])
            .fails(&["link \"l1\"", "<inertial><inertia ixx>", "too large"]),
        Case::new("gen: an origin with two numbers")
            .file("a.urdf", urdf("<origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/>", "<origin xyz=\"0 0 0.3\" rpy=\"0 0\"/>"))
            .args(&["gen", "{dir}/a.urdf"])
            .fails(&["joint \"shoulder\"", "<origin rpy>", "2 numbers", "want 3"]),
        Case::new("params: an inertia that is not positive definite")
            .file("a.urdf", urdf("ixx=\"0.01\" ixy=\"0\"", "ixx=\"0.01\" ixy=\"0.3\""))
            .args(&["params", "{dir}/a.urdf"])
            .fails(&["link `l1`", "negative principal moment"]),
        Case::new("eval: a negative mass")
            .file("a.urdf", urdf("<mass value=\"1.0\"/>", "<mass value=\"-1\"/>"))
            .args(&eval_args("{dir}/a.urdf", &EVAL2))
            .fails(&["link `l2`", "the mass must be a finite number ≥ 0 kg, got -1"]),
        Case::new("gen: a last link with no mass and no inertia (a placeholder finger)")
            .file("a.urdf", urdf(MASSIVE_L2, MASSLESS_L2))
            .args(&["gen", "{dir}/a.urdf", "--stats"])
            .warns(&["joint 2 (`elbow`) moves no inertia", "`l2`", "the mass matrix is singular"]),
        Case::new("eval --generated: the forward dynamics of a joint that moves no inertia")
            .file("a.urdf", urdf(MASSIVE_L2, MASSLESS_L2))
            .args(&["eval", "{dir}/a.urdf", "--q", "0.1,0.2", "--qd", "0.3,-0.1", "--qdd", "0,1", "--generated"])
            .fails(&["forward_dynamics", "H(q) is singular", "joint 2 (`elbow`)", "moves no inertia"]),
        Case::new("graph: a zero-length axis")
            .file("a.urdf", urdf("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>"))
            .args(&["graph", "{dir}/a.urdf"])
            .fails(&["joint `elbow`", "axis (0, 0, 0)"]),
        Case::new("inspect: a parent link that does not exist")
            .file("a.urdf", urdf("<parent link=\"l1\"/>", "<parent link=\"link1\"/>"))
            .args(&["inspect", "{dir}/a.urdf"])
            .fails(&["joint `elbow`", "parent link `link1` is not defined"]),
        Case::new("gen: joints that form a loop")
            .file("a.urdf", urdf("<parent link=\"base\"/>", "<parent link=\"l2\"/>"))
            .args(&["gen", "{dir}/a.urdf"])
            .fails(&["cycle"]),
        Case::new("params: two root links")
            .file("a.urdf", urdf("<link name=\"base\"/>", "<link name=\"base\"/>\n  <link name=\"table\"/>"))
            .args(&["params", "{dir}/a.urdf"])
            .fails(&["several root links", "`table`"]),
        Case::new("eval: --base names a missing link")
            .file("a.urdf", ARM)
            .args(&["eval", "{dir}/a.urdf", "--base", "nope", "--q", "0,0", "--qd", "0,0", "--qdd", "0,0"])
            .fails(&["base link `nope`"]),
        Case::new("inspect: --tip names a missing link")
            .file("a.urdf", ARM)
            .args(&["inspect", "{dir}/a.urdf", "--tip", "gripper"])
            .fails(&["`gripper`", "no such link"]),
        Case::new("graph: two joints with one name")
            .file("a.urdf", urdf("<joint name=\"elbow\"", "<joint name=\"shoulder\""))
            .args(&["graph", "{dir}/a.urdf"])
            .fails(&["joint `shoulder` is defined twice"]),
        Case::new("eval: a mismatched end tag")
            .file("a.urdf", urdf("    </inertial>\n  </link>\n  <link name=\"l2\">", "    </inertia>\n  </link>\n  <link name=\"l2\">"))
            .args(&eval_args("{dir}/a.urdf", &EVAL2))
            .fails(&["malformed URDF", "</inertia>", "line 9, column"]),
        Case::new("gen: a file cut short")
            .file("a.urdf", &ARM[..ARM.find("<joint name=\"elbow\"").unwrap_or(ARM.len())])
            .args(&["gen", "{dir}/a.urdf"])
            .fails(&["`<robot>`", "line 2, column 1", "not closed"]),
        Case::new("params: an unknown joint type")
            .file("a.urdf", urdf("type=\"revolute\"", "type=\"ball\""))
            .args(&["params", "{dir}/a.urdf"])
            .fails(&["joint \"shoulder\"", "<joint type>", "ball", "line 18"]),
        Case::new("inspect: a joint without a child")
            .file("a.urdf", urdf("    <child link=\"l2\"/>\n", ""))
            .args(&["inspect", "{dir}/a.urdf"])
            .fails(&["joint \"elbow\"", "<child>", "line 26"]),
        Case::new("graph: a link without a name")
            .file("a.urdf", urdf("<link name=\"l2\">", "<link>"))
            .args(&["graph", "{dir}/a.urdf"])
            .fails(&["<link>", "`name`", "line 11"]),
        Case::new("eval: a mass without a value")
            .file("a.urdf", urdf("<mass value=\"1.0\"/>", "<mass/>"))
            .args(&eval_args("{dir}/a.urdf", &EVAL2))
            .fails(&["link \"l2\"", "<inertial><mass>", "`value`"]),
        Case::new("gen: a URDF 1.0 limit without velocity")
            .file("a.urdf", urdf("velocity=\"3\" effort=\"50\"/>\n  </joint>\n</robot>", "effort=\"50\"/>\n  </joint>\n</robot>"))
            .args(&["gen", "{dir}/a.urdf"])
            .fails(&["joint \"elbow\"", "<limit>", "`velocity`"]),
        Case::new("inspect: an empty URDF").file("a.urdf", "").args(&["inspect", "{dir}/a.urdf"]).fails(&["a.urdf", "no `<robot>`"]),
        Case::new("params: an SDF file named .urdf")
            .file("a.urdf", "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\"><model name=\"m\"/></sdf>\n")
            .args(&["params", "{dir}/a.urdf"])
            .fails(&["`<sdf>`", "line 2"]),
        Case::new("gen: the robot is named self")
            .file("a.urdf", urdf("<robot name=\"arm2\">", "<robot name=\"self\">"))
            .args(&["gen", "{dir}/a.urdf", "--stats"])
            .fails(&["<robot name=\"self\">", "--type-name"]),
        Case::new("eval: a UTF-8 byte-order mark works")
            .file("a.urdf", format!("\u{feff}{ARM}"))
            .args(&eval_args("{dir}/a.urdf", &EVAL2))
            .succeeds(&["arm2"]),
        Case::new("params: CRLF line endings work")
            .file("a.urdf", ARM.replace('\n', "\r\n"))
            .args(&["params", "{dir}/a.urdf"])
            .succeeds(&["arm2"]),
        Case::new("gen: meshes, materials, Gazebo tags and comments are ignored")
            .file(
                "a.urdf",
                urdf(
                    "  <link name=\"base\"/>",
                    "  <!-- exported by a CAD tool -->\n  <material name=\"grey\"><color rgba=\"0.5 0.5 0.5 1\"/><texture/></material>\n  \
                     <link name=\"base\"><visual><geometry><mesh filename=\"package://arm/base.dae\" scale=\"1 1\"/></geometry></visual>\
                     <collision><geometry><box size=\"1 1\"/></geometry></collision></link>\n  \
                     <gazebo reference=\"base\"><material>Gazebo/Grey</material><plugin name=\"p\" filename=\"x.so\"/></gazebo>\n  \
                     <transmission name=\"t\"><joint name=\"shoulder\"><hardwareInterface>E</hardwareInterface></joint></transmission>",
                ),
            )
            .args(&["gen", "{dir}/a.urdf", "--stats"])
            .succeeds(&["inverse_dynamics"]),
        Case::new("eval: huge velocities overflow the Coriolis torques")
            .file("a.urdf", ARM)
            .args(&["eval", "{dir}/a.urdf", "--q", "0.1,0.2", "--qd", "1e200,1e200", "--qdd", "0,0"])
            .fails(&["Coriolis", "not finite", "overflow"]),
    ]
}

fn state_and_size_cases() -> Vec<Case> {
    let (t60, t200, u60, u200) = (toml_chain(60), toml_chain(200), urdf_chain(60), urdf_chain(200));
    let (z12, z200) = (zeros(12), zeros(200));
    let e200 = ["eval", "{dir}/c.toml", "--q", &z200, "--qd", &z200, "--qdd", &z200];
    let u_e200 = ["eval", "{dir}/c.urdf", "--q", &z200, "--qd", &z200, "--qdd", &z200];
    vec![
        Case::new("eval --json: huge velocities are an error, not null")
            .args(&["eval", "scara", "--q", "0,0,0,0", "--qd", "1e200,1e200,0,0", "--qdd", "0,0,0,0", "--json"])
            .fails(&["Coriolis", "joint 1", "not finite"]),
        Case::new("eval: NaN positions are refused")
            .args(&["eval", "scara", "--q", "nan,0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0"])
            .fails(&["--q", "`nan`", "entry 1"]),
        Case::new("eval: an infinite acceleration is refused")
            .args(&["eval", "scara", "--q", "0,0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,-inf,0", "--json"])
            .fails(&["--qdd", "entry 3"]),
        Case::new("eval: a huge acceleration overflows the torque")
            .args(&["eval", "scara", "--q", "0,0,0,0", "--qd", "0,0,0,0", "--qdd", "1e308,1e308,1e308,1e308"])
            .fails(&["not finite", "overflow"]),
        Case::new("gen: a 60-joint chain is refused, naming the option")
            .file("c.toml", &t60)
            .args(&["gen", "{dir}/c.toml"])
            .fails(&["60 joints", "--max-joints 40", "--max-joints 60"])
            .within(20),
        Case::new("params: a 60-joint URDF chain is refused, naming the option")
            .file("c.urdf", &u60)
            .args(&["params", "{dir}/c.urdf"])
            .fails(&["60 joints", "--max-joints"])
            .within(20),
        Case::new("graph: a 200-joint chain is refused, naming the option")
            .file("c.toml", &t200)
            .args(&["graph", "{dir}/c.toml", "--format", "json"])
            .fails(&["200 joints", "--max-joints"])
            .within(20),
        Case::new("eval: a 200-joint chain is refused, naming the option")
            .file("c.toml", &t200)
            .args(&e200)
            .fails(&["200 joints", "--max-joints 100"])
            .within(20),
        Case::new("eval: a 200-joint URDF chain is refused, naming the option")
            .file("c.urdf", &u200)
            .args(&u_e200)
            .fails(&["200 joints", "--max-joints"])
            .within(20),
        Case::new("inspect: a 60-joint chain is refused by its size, quickly")
            .file("c.toml", &t60)
            .args(&["inspect", "{dir}/c.toml"])
            .fails(&["too large", "--max-terms"])
            .within(30),
        Case::new("inspect: a 200-joint URDF chain is refused by its size, quickly")
            .file("c.urdf", &u200)
            .args(&["inspect", "{dir}/c.urdf"])
            .fails(&["too large", "--max-terms"])
            .within(30),
        Case::new("eval: a 12-joint chain evaluates")
            .file("c.toml", toml_chain(12))
            .args(&["eval", "{dir}/c.toml", "--q", &z12, "--qd", &z12, "--qdd", &z12, "--json"])
            .succeeds(&["\"tau\""])
            .within(30),
        Case::new("list: the built-in robots").args(&["list"]).succeeds(&["scara", "puma560_urdf", "emps"]),
        Case::new("list: an argument it does not take").args(&["list", "scara"]).usage(&["scara"]),
    ]
}

#[test]
fn hostile_descriptions() {
    let cases: Vec<Case> = [toml_cases(), urdf_cases(), state_and_size_cases()].into_iter().flatten().collect();
    assert!(cases.len() >= 55, "{} cases", cases.len());
    run_all(cases);
}
