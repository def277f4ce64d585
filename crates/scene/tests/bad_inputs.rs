//! Every bad-input case gives its error: the file, the field path and words of the rule.

use cspace_scene::{ErrorKind, Scene, SceneError};

const ARM: &str = "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n";

fn with_arm(rest: &str) -> String {
    format!("{ARM}{rest}")
}

fn arm_with(line: &str) -> String {
    format!("[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n{line}\n")
}

fn obstacle(entry: &str) -> String {
    with_arm(&format!("[[obstacles]]\n{entry}\n"))
}

fn query(body: &str) -> String {
    with_arm(&format!("[query]\n{body}\n"))
}

/// (case, TOML text, expected field, words the message must contain).
fn cases() -> Vec<(&'static str, String, &'static str, Vec<&'static str>)> {
    vec![
        ("empty file", String::new(), "arm", vec!["missing", "[arm]"]),
        (
            "max velocity count",
            arm_with("max_velocity = [1.0]"),
            "arm.max_velocity",
            vec!["1 values given", "2 joints", "rad/s"],
        ),
        (
            "max velocity zero",
            arm_with("max_velocity = [1.0, 0.0]"),
            "arm.max_velocity[1]",
            vec!["0.0", "finite number from 1e-6 to 1e6 rad/s"],
        ),
        (
            "max acceleration nan",
            arm_with("max_acceleration = [nan, 1.0]"),
            "arm.max_acceleration[0]",
            vec!["NaN", "rad/s²"],
        ),
        (
            "max acceleration negative",
            arm_with("max_acceleration = [2.0, -2.0]"),
            "arm.max_acceleration[1]",
            vec!["-2.0", "finite number"],
        ),
        (
            "only comments",
            "# nothing here\n".into(),
            "arm",
            vec!["missing", "[arm]"],
        ),
        (
            "not TOML",
            "this is not toml\n".into(),
            "(document)",
            vec!["not valid TOML"],
        ),
        (
            "unclosed array",
            "[arm]\nbase = [0.5, 0.5\n".into(),
            "(document)",
            vec!["not valid TOML", "`]`"],
        ),
        (
            "unknown top-level field",
            with_arm("colour = \"red\"\n"),
            "arm.colour",
            vec!["unknown field `colour`", "base", "links"],
        ),
        (
            "unknown table",
            with_arm("[wrkspace]\nmin = [0.0, 0.0]\n"),
            "wrkspace",
            vec!["unknown field `wrkspace`", "workspace"],
        ),
        (
            "unknown circle field",
            obstacle("circle = { center = [0.1, 0.1], radius = 0.1, fill = 1 }"),
            "obstacles[0].circle.fill",
            vec!["unknown field `fill`", "center", "radius"],
        ),
        (
            "unknown query field",
            query("start = [0.0, 0.0]\ngoal = [1.0, 1.0]\nend = [1.0, 1.0]"),
            "query.end",
            vec!["unknown field `end`", "goal_point"],
        ),
        (
            "wrong type",
            obstacle("circle = { center = [0.1, 0.1], radius = \"big\" }"),
            "obstacles[0].circle.radius",
            vec!["invalid type", "string"],
        ),
        (
            "circle as an array",
            obstacle("circle = [[0.1, 0.1], 0.1]"),
            "obstacles[0].circle",
            vec!["invalid type", "expected a table"],
        ),
        (
            "arm as an array",
            "arm = [[0.5, 0.5], [0.25]]\n".into(),
            "arm",
            vec!["invalid type", "expected a table"],
        ),
        (
            "obstacles as a table",
            with_arm("[obstacles]\ncircle = { center = [0.1, 0.1], radius = 0.1 }\n"),
            "obstacles",
            vec!["invalid type", "expected a sequence"],
        ),
        (
            "bad angle convention",
            arm_with("angles = \"sideways\""),
            "arm.angles",
            vec!["sideways", "relative", "absolute"],
        ),
        (
            "missing arm",
            "name = \"x\"\n[[obstacles]]\ncircle = { center = [0.1, 0.1], radius = 0.1 }\n".into(),
            "arm",
            vec!["missing", "base", "links"],
        ),
        (
            "missing base",
            "[arm]\nlinks = [0.25]\n".into(),
            "arm.base",
            vec!["missing", "[x, y]"],
        ),
        (
            "missing links",
            "[arm]\nbase = [0.5, 0.5]\n".into(),
            "arm.links",
            vec!["missing", "links"],
        ),
        (
            "zero links",
            "[arm]\nbase = [0.5, 0.5]\nlinks = []\n".into(),
            "arm.links",
            vec!["at least one link", "none"],
        ),
        (
            "link length 0",
            "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.0]\n".into(),
            "arm.links[1]",
            vec!["link length 0", "> 0"],
        ),
        (
            "link length negative",
            "[arm]\nbase = [0.5, 0.5]\nlinks = [-0.25, 0.25]\n".into(),
            "arm.links[0]",
            vec!["-0.25", "> 0"],
        ),
        (
            "link length NaN",
            "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, nan]\n".into(),
            "arm.links[1]",
            vec!["NaN", "finite"],
        ),
        (
            "link length inf",
            "[arm]\nbase = [0.5, 0.5]\nlinks = [inf, 0.25]\n".into(),
            "arm.links[0]",
            vec!["inf", "finite"],
        ),
        (
            "link length -inf",
            "[arm]\nbase = [0.5, 0.5]\nlinks = [-inf]\n".into(),
            "arm.links[0]",
            vec!["-inf", "finite"],
        ),
        (
            "link length absurd",
            "[arm]\nbase = [0.5, 0.5]\nlinks = [1e300]\n".into(),
            "arm.links[0]",
            vec!["1e300", "at most 1e6"],
        ),
        (
            "link radius negative",
            arm_with("link_radius = -0.01"),
            "arm.link_radius",
            vec!["-0.01", ">= 0"],
        ),
        (
            "link radius NaN",
            arm_with("link_radius = nan"),
            "arm.link_radius",
            vec!["NaN", "finite"],
        ),
        (
            "base of 3 numbers",
            "[arm]\nbase = [0.5, 0.5, 0.0]\nlinks = [0.25]\n".into(),
            "arm.base",
            vec!["expected 2 numbers", "got 3"],
        ),
        (
            "base of 1 number",
            "[arm]\nbase = [0.5]\nlinks = [0.25]\n".into(),
            "arm.base",
            vec!["expected 2 numbers", "got 1"],
        ),
        (
            "base NaN",
            "[arm]\nbase = [nan, 0.5]\nlinks = [0.25]\n".into(),
            "arm.base",
            vec!["NaN", "finite"],
        ),
        (
            "base 1e300",
            "[arm]\nbase = [1e300, 0.5]\nlinks = [0.25]\n".into(),
            "arm.base",
            vec!["1e300", "±1e6"],
        ),
        (
            "circle radius 0",
            obstacle("circle = { center = [0.1, 0.1], radius = 0.0 }"),
            "obstacles[0].circle.radius",
            vec!["circle radius 0", "> 0"],
        ),
        (
            "circle radius negative",
            obstacle("circle = { center = [0.1, 0.1], radius = -0.1 }"),
            "obstacles[0].circle.radius",
            vec!["-0.1", "> 0"],
        ),
        (
            "circle radius NaN",
            obstacle("circle = { center = [0.1, 0.1], radius = nan }"),
            "obstacles[0].circle.radius",
            vec!["NaN", "finite"],
        ),
        (
            "circle radius inf",
            obstacle("circle = { center = [0.1, 0.1], radius = inf }"),
            "obstacles[0].circle.radius",
            vec!["inf", "finite"],
        ),
        (
            "circle missing radius",
            obstacle("circle = { center = [0.1, 0.1] }"),
            "obstacles[0].circle.radius",
            vec!["missing", "radius"],
        ),
        (
            "circle centre of 3",
            obstacle("circle = { center = [0.1, 0.1, 0.1], radius = 0.1 }"),
            "obstacles[0].circle.center",
            vec!["expected 2 numbers", "got 3"],
        ),
        (
            "circle centre 1e300",
            obstacle("circle = { center = [1e300, 0.1], radius = 0.1 }"),
            "obstacles[0].circle.center",
            vec!["1e300", "±1e6"],
        ),
        (
            "third obstacle bad",
            with_arm(
                "[[obstacles]]\ncircle = { center = [0.1, 0.1], radius = 0.1 }\n[[obstacles]]\ncircle = { center = [0.9, 0.1], radius = 0.1 }\n[[obstacles]]\ncircle = { center = [0.9, 0.9], radius = -1.0 }\n",
            ),
            "obstacles[2].circle.radius",
            vec!["-1", "> 0"],
        ),
        (
            "obstacle with both",
            obstacle(
                "circle = { center = [0.1, 0.1], radius = 0.1 }\npolygon = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]",
            ),
            "obstacles[0]",
            vec!["both", "exactly one"],
        ),
        (
            "obstacle with neither",
            with_arm("[[obstacles]]\n"),
            "obstacles[0]",
            vec!["empty", "circle", "polygon"],
        ),
        (
            "polygon with 2 vertices",
            obstacle("polygon = [[0.0, 0.0], [1.0, 0.0]]"),
            "obstacles[0].polygon",
            vec!["at least 3 vertices", "got 2"],
        ),
        (
            "polygon with no vertices",
            obstacle("polygon = []"),
            "obstacles[0].polygon",
            vec!["at least 3 vertices", "got 0"],
        ),
        (
            "polygon vertex of 3 numbers",
            obstacle("polygon = [[0.0, 0.0], [1.0, 0.0, 2.0], [0.0, 1.0]]"),
            "obstacles[0].polygon[1]",
            vec!["expected 2 numbers", "got 3"],
        ),
        (
            "polygon consecutive repeated vertex",
            obstacle("polygon = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]"),
            "obstacles[0].polygon",
            vec!["vertices 1 and 2", "same point"],
        ),
        (
            "polygon repeated vertex apart",
            obstacle(
                "polygon = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.5], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]]",
            ),
            "obstacles[0].polygon",
            vec!["vertices 2 and 5", "same point"],
        ),
        (
            "polygon collinear",
            obstacle("polygon = [[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]"),
            "obstacles[0].polygon",
            vec!["zero area", "collinear"],
        ),
        (
            "polygon bow-tie",
            obstacle("polygon = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]"),
            "obstacles[0].polygon",
            vec!["cross", "self-intersecting", "simple"],
        ),
        (
            "polygon spike",
            obstacle(
                "polygon = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 2.0], [1.0, 1.5], [0.0, 1.0]]",
            ),
            "obstacles[0].polygon",
            vec!["simple"],
        ),
        (
            "polygon vertex NaN",
            obstacle("polygon = [[0.0, 0.0], [nan, 0.0], [0.0, 1.0]]"),
            "obstacles[0].polygon[1]",
            vec!["NaN", "finite"],
        ),
        (
            "polygon vertex 1e300",
            obstacle("polygon = [[0.0, 0.0], [1e300, 0.0], [0.0, 1.0]]"),
            "obstacles[0].polygon[1]",
            vec!["1e300", "±1e6"],
        ),
        (
            "limits lo = hi",
            arm_with("limits = [[-1.0, 1.0], [0.5, 0.5]]"),
            "arm.limits[1]",
            vec!["lo must be below hi", "[0.5, 0.5]"],
        ),
        (
            "limits lo > hi",
            arm_with("limits = [[1.0, -1.0], [-1.0, 1.0]]"),
            "arm.limits[0]",
            vec!["lo must be below hi"],
        ),
        (
            "limits span over 2π",
            arm_with("limits = [[-4.0, 4.0], [-1.0, 1.0]]"),
            "arm.limits[0]",
            vec!["at most one turn", "2π"],
        ),
        (
            "limits outside ±4π",
            arm_with("limits = [[-1.0, 1.0], [12.0, 13.0]]"),
            "arm.limits[1]",
            vec!["within [-4π, 4π]"],
        ),
        (
            "limits NaN",
            arm_with("limits = [[nan, 1.0], [-1.0, 1.0]]"),
            "arm.limits[0]",
            vec!["finite"],
        ),
        (
            "limits wrong count",
            arm_with("limits = [[-1.0, 1.0]]"),
            "arm.limits",
            vec!["1 limits given", "2 joints", "one [lo, hi] pair per joint"],
        ),
        (
            "limit of 3 numbers",
            arm_with("limits = [[-1.0, 1.0], [-1.0, 0.0, 1.0]]"),
            "arm.limits[1]",
            vec!["expected 2 numbers [lo, hi]", "got 3"],
        ),
        (
            "workspace min = max",
            with_arm("[workspace]\nmin = [0.0, 0.0]\nmax = [1.0, 0.0]\n"),
            "workspace.max",
            vec!["must be above min"],
        ),
        (
            "workspace min > max",
            with_arm("[workspace]\nmin = [2.0, 0.0]\nmax = [1.0, 1.0]\n"),
            "workspace.max",
            vec!["must be above min"],
        ),
        (
            "workspace of 3 numbers",
            with_arm("[workspace]\nmin = [0.0, 0.0, 0.0]\n"),
            "workspace.min",
            vec!["expected 2 numbers", "got 3"],
        ),
        (
            "workspace inf",
            with_arm("[workspace]\nmax = [inf, 1.0]\n"),
            "workspace.max",
            vec!["inf", "finite"],
        ),
        (
            "start of wrong length",
            query("start = [0.0, 0.0, 0.0]\ngoal = [1.0, 1.0]"),
            "query.start",
            vec!["3 angles", "2 joints"],
        ),
        (
            "goal of wrong length",
            query("start = [0.0, 0.0]\ngoal = [1.0]"),
            "query.goal",
            vec!["1 angles", "2 joints"],
        ),
        (
            "start NaN",
            query("start = [0.0, nan]\ngoal = [1.0, 1.0]"),
            "query.start[1]",
            vec!["NaN", "finite"],
        ),
        (
            "goal inf",
            query("start = [0.0, 0.0]\ngoal = [inf, 1.0]"),
            "query.goal[0]",
            vec!["inf", "finite"],
        ),
        (
            "start missing",
            query("goal = [1.0, 1.0]"),
            "query.start",
            vec!["missing", "start"],
        ),
        (
            "both goal and goal_point",
            query("start = [0.0, 0.0]\ngoal = [1.0, 1.0]\ngoal_point = [0.6, 0.6]"),
            "query",
            vec!["both", "goal", "goal_point", "exactly one"],
        ),
        (
            "neither goal nor goal_point",
            query("start = [0.0, 0.0]"),
            "query.goal",
            vec!["missing", "goal", "goal_point"],
        ),
        (
            "goal point out of reach",
            query("start = [0.0, 0.0]\ngoal_point = [1.5, 0.5]"),
            "query.goal_point",
            vec!["out of reach", "1.000000 m from the base"],
        ),
        (
            "goal point of 3 numbers",
            query("start = [0.0, 0.0]\ngoal_point = [0.6, 0.6, 0.0]"),
            "query.goal_point",
            vec!["expected 2 numbers", "got 3"],
        ),
        (
            "goal outside limits",
            arm_with(
                "limits = [[-1.0, 1.0], [-1.0, 1.0]]\n[query]\nstart = [0.0, 0.0]\ngoal = [0.5, 2.0]",
            ),
            "query.goal[1]",
            vec!["outside joint 1's limits", "[-1.0, 1.0]"],
        ),
    ]
}

fn assert_error(case: &str, err: &SceneError, file: &str, field: &str, words: &[&str]) {
    assert_eq!(err.file, file, "{case}: file in {err}");
    assert_eq!(err.field, field, "{case}: field in `{err}`");
    let shown = err.to_string();
    assert!(
        shown.starts_with(&format!("{file}: {field}: ")),
        "{case}: display `{shown}`"
    );
    for w in words {
        assert!(
            err.message.contains(w),
            "{case}: message `{}` should contain `{w}`",
            err.message
        );
    }
}

#[test]
fn every_bad_input_gives_its_error() {
    let cases = cases();
    assert!(cases.len() >= 60);
    for (case, text, field, words) in &cases {
        match Scene::from_toml_str(text, "bad.toml") {
            Ok(scene) => panic!("{case}: accepted as {scene:?}"),
            Err(err) => assert_error(case, &err, "bad.toml", field, words),
        }
    }
}

fn star(n: usize) -> String {
    let pts: Vec<String> = (0..n)
        .map(|k| {
            let a = k as f64 / n as f64 * std::f64::consts::TAU;
            let r = if k % 2 == 0 { 0.4 } else { 0.2 };
            format!("[{:?}, {:?}]", 0.5 + r * a.cos(), 0.5 + r * a.sin())
        })
        .collect();
    format!("[[obstacles]]\npolygon = [{}]\n", pts.join(", "))
}

#[test]
fn polygon_size_is_bounded() {
    let ok = Scene::from_toml_str(
        &with_arm(&star(cspace_scene::MAX_POLYGON_VERTICES)),
        "s.toml",
    );
    let ok = ok.expect("the largest allowed star polygon");
    assert_eq!(ok.obstacles.len(), 1);
    let err = Scene::from_toml_str(
        &with_arm(&star(cspace_scene::MAX_POLYGON_VERTICES + 2)),
        "s.toml",
    )
    .expect_err("too many vertices");
    assert_error(
        "big polygon",
        &err,
        "s.toml",
        "obstacles[0].polygon",
        &["at most 512 vertices", "514", "split"],
    );
    let many = star(200).repeat(cspace_scene::MAX_TOTAL_POLYGON_VERTICES / 200 + 1);
    let err = Scene::from_toml_str(&with_arm(&many), "s.toml").expect_err("too many in all");
    assert_error(
        "many polygons",
        &err,
        "s.toml",
        "obstacles",
        &["in all", "100000"],
    );
}

#[test]
fn syntax_errors_carry_line_and_column() {
    let text = "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\ncolour = 3\n";
    let err = Scene::from_toml_str(text, "c.toml").expect_err("unknown field");
    assert_eq!(err.kind, ErrorKind::Syntax);
    let loc = err.location.expect("location");
    assert_eq!((loc.line, loc.column), (4, 1));
    assert!(err.to_string().ends_with("(line 4, column 1)"), "{err}");

    let text = "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n\n[[obstacles]]\ncircle = { center = [0, 0], radius = \"r\" }\n";
    let err = Scene::from_toml_str(text, "c.toml").expect_err("wrong type");
    let loc = err.location.expect("location");
    assert_eq!(loc.line, 6);
    assert_eq!(
        &text.lines().nth(5).expect("line 6")[loc.column - 1..],
        "\"r\" }"
    );

    let err = Scene::from_toml_str("[arm\n", "c.toml").expect_err("bad header");
    assert_eq!(err.location.map(|l| l.line), Some(1));
    // Validation errors (well-formed text, bad values) have a field but no location.
    let err =
        Scene::from_toml_str("[arm]\nbase = [0, 0]\nlinks = [0]\n", "c.toml").expect_err("zero");
    assert_eq!(err.kind, ErrorKind::Invalid);
    assert_eq!(err.location, None);
}

#[test]
fn integers_are_read_as_numbers() {
    let s =
        Scene::from_toml_str("[arm]\nbase = [0, 1]\nlinks = [2]\n", "i.toml").expect("integers");
    assert_eq!(s.arm.links(), &[2.0]);
    assert_eq!(s.arm.base().y, 1.0);
}

#[test]
fn start_or_goal_in_collision_is_reported_by_check_query_free() {
    // Arm straight right at (0,0) runs through the disc.
    let text = "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n[[obstacles]]\ncircle = { center = [0.1, 0.5], radius = 0.05 }\n[[obstacles]]\ncircle = { center = [0.9, 0.5], radius = 0.05 }\n[query]\nstart = [1.5, 0.0]\ngoal = [0.0, 0.0]\n";
    let scene = Scene::from_toml_str(text, "hit.toml").expect("valid file");
    let err = scene.check_query_free().expect_err("goal collides");
    assert_error(
        "goal in collision",
        &err,
        "hit.toml",
        "query.goal",
        &[
            "in collision",
            "link 2 touches obstacle 2 (obstacles[1])",
            "collision-free",
        ],
    );
    let mut flipped = scene.clone();
    if let Some(q) = &mut flipped.query {
        q.start = vec![std::f64::consts::PI, 0.0];
    }
    let err = flipped.check_query_free().expect_err("start collides");
    assert_eq!(err.field, "query.start");
    assert!(err.message.contains("obstacles[0]"), "{err}");
}

#[test]
fn check_configuration_names_the_field() {
    let seed = Scene::seed();
    let err = seed
        .check_configuration("--theta", &[0.1, 0.2, 0.3])
        .expect_err("3 angles");
    assert_error(
        "theta length",
        &err,
        "seed.toml",
        "--theta",
        &["3 angles", "2 joints"],
    );
    let err = seed
        .check_configuration("--theta", &[0.1, f64::NAN])
        .expect_err("nan");
    assert_error(
        "theta nan",
        &err,
        "seed.toml",
        "--theta[1]",
        &["NaN", "finite"],
    );
    // Big angles are fine on unlimited joints: they wrap.
    seed.check_configuration("--theta", &[1e6, -1e6])
        .expect("wraps");
}

#[test]
fn load_reports_missing_files_and_json_errors() {
    let err = Scene::load(std::path::Path::new("/nonexistent/scene.toml")).expect_err("missing");
    assert_eq!(err.kind, ErrorKind::Io);
    assert_eq!(err.file, "/nonexistent/scene.toml");
    assert_eq!(err.field, "(file)");
    assert!(err.message.contains("cannot read"), "{err}");

    for (text, field, words) in [
        ("", "(document)", vec!["empty", "arm"]),
        ("{", "(document)", vec!["not valid JSON"]),
        ("[1, 2]", "(document)", vec!["one object"]),
        (
            "{\"arm\": {\"base\": [0, 0], \"links\": [1]}} extra",
            "(document)",
            vec!["not valid JSON", "trailing"],
        ),
        (
            "{\"arm\": {\"base\": [0, 0], \"links\": [1], \"colour\": 1}}",
            "arm.colour",
            vec!["unknown field `colour`"],
        ),
        (
            "{\"arm\": {\"base\": [0, 0], \"links\": [1]}, \"obstacles\": [{\"circle\": {\"center\": [0, 0], \"radius\": -1}}]}",
            "obstacles[0].circle.radius",
            vec!["-1", "> 0"],
        ),
    ] {
        let err = Scene::from_json_str(text, "bad.json").expect_err(text);
        assert_error(text, &err, "bad.json", field, &words);
    }
}

#[test]
fn deep_nesting_is_refused_without_overflowing_the_stack() {
    let depth = 100_000;
    for text in [
        format!("[arm]\nbase = {}\n", "[".repeat(depth)),
        format!("[arm]\nbase = {}{}\n", "[".repeat(depth), "]".repeat(depth)),
        format!("a = {}1{}\n", "{b = ".repeat(depth), "}".repeat(depth)),
    ] {
        let err = Scene::from_toml_str(&text, "deep.toml").expect_err("too deep");
        assert_eq!(err.kind, ErrorKind::Syntax, "{err}");
    }
    let text = format!("{{\"arm\": {{\"base\": {}", "[".repeat(depth));
    let err = Scene::from_json_str(&text, "deep.json").expect_err("too deep");
    assert_eq!(err.field, "arm.base[0]");
}

/// An unknown key of 100 000 characters is named by its beginning and its length, once in the
/// field path and once in the message, never echoed whole (it was, twice).
#[test]
fn a_huge_unknown_key_is_not_echoed() {
    let key = "k".repeat(100_000);
    for (text, origin) in [
        (
            format!("[arm]\nbase = [0.0, 0.0]\nlinks = [1.0, 1.0]\n{key} = 1\n"),
            "huge.toml",
        ),
        (
            format!("{{\"arm\": {{\"base\": [0, 0], \"links\": [1, 1], \"{key}\": 1}}}}"),
            "huge.json",
        ),
    ] {
        let err = if origin.ends_with(".json") {
            Scene::from_json_str(&text, origin)
        } else {
            Scene::from_toml_str(&text, origin)
        }
        .expect_err("unknown key");
        let shown = err.to_string();
        assert!(
            shown.len() < 1000,
            "{} bytes: {}",
            shown.len(),
            &shown[..200]
        );
        assert!(shown.contains("100000 characters"), "{shown}");
        assert!(shown.contains("unknown field"), "{shown}");
    }
}
