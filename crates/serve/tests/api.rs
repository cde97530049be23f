//! The API over real HTTP: the router on a 127.0.0.1:0 listener in the test's runtime, a
//! small HTTP/1.1 client on a plain socket, and every number checked against the library
//! call it comes from (bit for bit).

use std::time::{Duration, Instant};

use serde_json::{Value, json};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};
use walkspec_actuator::{Motor, load_motors_ron};
use walkspec_dynamics::Ground;
use walkspec_gait::WalkParams;
use walkspec_model::{Biped, JointName, joint_part};
use walkspec_pipeline::{Inputs, Workspace, estimate};
use walkspec_serve::{Limits, ServeState, serve};

/// The bundled motor catalogue.
fn motors() -> Vec<Motor> {
    load_motors_ron(include_str!("../../../fixtures/motors/catalogue.ron")).expect("catalogue")
}

/// Starts a server with `limits` on a free port; returns its address.
async fn start(limits: Limits) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").await.expect("bind");
    let addr = listener.local_addr().expect("addr").to_string();
    let state = ServeState::new(Biped::huang1999(), Ground::huang1999(), motors(), limits);
    tokio::spawn(serve(listener, state));
    addr
}

/// One answer: status, headers (lower-case names) and body.
struct Answer {
    status: u16,
    headers: Vec<(String, String)>,
    body: Vec<u8>,
}

impl Answer {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| {
            panic!(
                "not JSON ({e}): {}",
                String::from_utf8_lossy(&self.body[..self.body.len().min(300)])
            )
        })
    }
}

/// Sends one request (`Connection: close`) and reads the whole answer.
async fn request(addr: &str, method: &str, path: &str, body: &[u8]) -> Answer {
    let mut s = TcpStream::connect(addr).await.expect("connect");
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    s.write_all(head.as_bytes()).await.expect("write head");
    // A server may answer (and close) before reading a body over its limit.
    let _ = s.write_all(body).await;
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).await.expect("read");
    parse_answer(&raw)
}

fn parse_answer(raw: &[u8]) -> Answer {
    let end = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("end of head");
    let head = String::from_utf8_lossy(&raw[..end]).into_owned();
    let mut lines = head.split("\r\n");
    let status: u16 = lines
        .next()
        .and_then(|l| l.split(' ').nth(1))
        .and_then(|c| c.parse().ok())
        .expect("status line");
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_ascii_lowercase(), v.trim().to_string()))
        .collect();
    let mut body = raw[end + 4..].to_vec();
    let chunked = headers
        .iter()
        .any(|(n, v)| n == "transfer-encoding" && v.contains("chunked"));
    if chunked {
        body = dechunk(&body);
    }
    Answer {
        status,
        headers,
        body,
    }
}

fn dechunk(mut b: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let eol = b.windows(2).position(|w| w == b"\r\n").expect("chunk size");
        let size = usize::from_str_radix(std::str::from_utf8(&b[..eol]).unwrap().trim(), 16)
            .expect("hex size");
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&b[eol + 2..eol + 2 + size]);
        b = &b[eol + 4 + size..];
    }
}

async fn post(addr: &str, path: &str, body: &Value) -> Answer {
    request(addr, "POST", path, body.to_string().as_bytes()).await
}

/// The f64 at `v` (a JSON number).
fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(num).collect()
}

fn same(a: f64, b: f64, what: &str) {
    assert_eq!(a.to_bits(), b.to_bits(), "{what}: {a} != {b}");
}

/// A walk other than the bundled one, as the request's object and as the walk.
fn other_walk() -> (Value, WalkParams) {
    let mut w = WalkParams::huang1999();
    w.apex_height = 0.17;
    w.step_length = 0.45;
    (json!({"H_ao": 0.17, "D_s": 0.45}), w)
}

fn inputs(walk: WalkParams) -> Inputs {
    Inputs {
        walk,
        ..Inputs::huang1999()
    }
}

/// The six rows of `specs` against one window of the pipeline's specs.
fn check_specs(rows: &Value, want: &[walkspec_actuator::JointSpec; 6], what: &str) {
    let rows = rows.as_array().expect("rows");
    assert_eq!(rows.len(), 6);
    for (j, row) in JointName::ALL.iter().zip(rows) {
        let w = &want[j.index()];
        assert_eq!(row["joint"], j.name());
        let what = format!("{what} {}", j.name());
        same(num(&row["peak_torque"]), w.peak_torque.value, &what);
        same(num(&row["peak_speed"]), w.peak_speed.value, &what);
        same(num(&row["peak_power"]), w.peak_power.value, &what);
        same(num(&row["rms_torque"]), w.rms_torque, &what);
        same(num(&row["positive_work"]), w.positive_work, &what);
        same(num(&row["negative_work"]), w.negative_work, &what);
    }
}

#[tokio::test]
async fn the_page_and_its_assets_are_served_from_the_binary() {
    let addr = start(Limits::default()).await;
    let page = request(&addr, "GET", "/", b"").await;
    assert_eq!(page.status, 200);
    assert_eq!(
        page.header("content-type"),
        Some("text/html; charset=utf-8")
    );
    let html = String::from_utf8(page.body).unwrap();
    assert!(html.contains("/assets/app.js") && html.contains("/assets/app.css"));
    for (name, ty) in [
        ("app.js", "text/javascript; charset=utf-8"),
        ("app.css", "text/css; charset=utf-8"),
        ("uPlot.iife.min.js", "text/javascript; charset=utf-8"),
        ("uPlot.min.css", "text/css; charset=utf-8"),
    ] {
        let a = request(&addr, "GET", &format!("/assets/{name}"), b"").await;
        assert_eq!(a.status, 200, "{name}");
        assert_eq!(a.header("content-type"), Some(ty), "{name}");
    }
    for path in [
        "/assets/nope.js",
        "/assets/..%2F..%2FCargo.toml",
        "/assets/../Cargo.toml",
        "/assets/",
        "/nope",
        "/api/nope",
    ] {
        let a = request(&addr, "GET", path, b"").await;
        assert_eq!(a.status, 404, "{path}");
        assert!(a.json()["error"].is_string(), "{path}");
        assert_eq!(a.json()["field"], Value::Null, "{path}");
    }
    for (method, path) in [
        ("POST", "/api/defaults"),
        ("GET", "/api/plan"),
        ("PUT", "/"),
    ] {
        let a = request(&addr, method, path, b"").await;
        assert_eq!(a.status, 405, "{method} {path}");
        assert!(a.json()["error"].as_str().unwrap().contains("not allowed"));
    }
}

#[tokio::test]
async fn defaults_give_the_bundled_walk_its_ranges_and_the_motors() {
    let addr = start(Limits::default()).await;
    let a = request(&addr, "GET", "/api/defaults", b"").await;
    assert_eq!(a.status, 200);
    assert_eq!(a.header("content-type"), Some("application/json"));
    let d = a.json();
    let walk: WalkParams = serde_json::from_value(d["walk"].clone()).unwrap();
    assert_eq!(walk, WalkParams::huang1999());
    assert_eq!(
        d["walk"],
        serde_json::to_value(WalkParams::huang1999()).unwrap()
    );
    for name in WalkParams::PARAMETERS {
        let r = &d["ranges"][name];
        let (lo, hi, step) = (num(&r["min"]), num(&r["max"]), num(&r["step"]));
        let v = walk.get(name).unwrap();
        assert!(lo <= v && v <= hi && step > 0.0, "{name}: {r}");
    }
    let names: Vec<String> = motors().into_iter().map(|m| m.name).collect();
    assert_eq!(d["motors"], json!(names));
}

#[tokio::test]
async fn plan_answers_what_walkspec_gait_plans() {
    let addr = start(Limits::default()).await;
    let (given, walk) = other_walk();
    let a = post(&addr, "/api/plan", &json!({ "walk": given })).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let p = a.json();
    let robot = Biped::huang1999();
    let pattern = walkspec_gait::plan(&robot, &walk).unwrap();
    let r = pattern.search();
    assert_eq!(p["walk"], serde_json::to_value(&walk).unwrap());
    same(num(&p["x_sd"]), r.x_sd, "x_sd");
    same(num(&p["x_ed"]), r.x_ed, "x_ed");
    same(num(&p["margin"]), r.steady.overall, "margin");
    same(num(&p["margin_whole"]), r.margin.overall, "margin_whole");
    same(num(&p["duration"]), pattern.duration(), "duration");
    same(num(&p["step_period"]), walk.step_period, "step_period");
    let (t0, t1) = pattern.steady_window();
    assert_eq!(nums(&p["steady_window"]), vec![t0, t1]);
    // Frames at 50 per second over the whole walk, the hip where the pattern puts it.
    let names = p["point_names"].as_array().unwrap();
    assert_eq!(names.len(), 10);
    assert_eq!(names[1], "hip");
    let ft = nums(&p["frames"]["t"]);
    let points = p["frames"]["points"].as_array().unwrap();
    assert_eq!(
        ft.len(),
        (pattern.duration() * 50.0 + 1e-9).floor() as usize + 1
    );
    assert_eq!(points.len(), ft.len());
    for (k, (&t, frame)) in ft.iter().zip(points).enumerate() {
        same(t, (k as f64 / 50.0).min(pattern.duration()), "frame t");
        let q = pattern.eval(t).q;
        let frame = frame.as_array().unwrap();
        assert_eq!(frame.len(), 10);
        assert_eq!(nums(&frame[1]), vec![q[0], q[1]], "hip at {t}");
    }
    // The ZMP and support interval of Pattern::sample.
    let traj = pattern.sample(&robot);
    let zmp = &p["zmp"];
    let zt = nums(&zmp["t"]);
    assert_eq!(zt.len(), traj.samples.len());
    for (i, s) in traj.samples.iter().enumerate() {
        same(zt[i], s.t, "zmp t");
        same(num(&zmp["x"][i]), s.zmp_x, "zmp x");
        assert_eq!(nums(&zmp["support"][i]), vec![s.support.0, s.support.1]);
        assert_eq!(zmp["phase"][i], s.phase.name());
    }
}

#[tokio::test]
async fn specs_estimate_equals_the_pipeline_estimate() {
    let addr = start(Limits::default()).await;
    let (given, walk) = other_walk();
    let a = post(
        &addr,
        "/api/specs",
        &json!({ "walk": given, "simulate": false }),
    )
    .await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let s = a.json();
    let inputs = inputs(walk);
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
    let mut ws = Workspace::new(&inputs);
    let est = estimate(&mut ws, &inputs, &pattern).unwrap();
    assert_eq!(s["simulated"], false);
    assert!(s.get("walked").is_none());
    same(num(&s["margin"]), pattern.search().steady.overall, "margin");
    check_specs(&s["specs"], &est.specs.steady, "specs");
    check_specs(&s["estimate"], &est.specs.steady, "estimate");
    // The series: the estimate's samples in the steady window, torque, speed and power.
    let (t0, t1) = pattern.steady_window();
    let st = nums(&s["series"]["t"]);
    let first = est.t.iter().position(|&t| t >= t0 - 1e-9).unwrap();
    assert!(!st.is_empty() && st.len() <= est.t.len());
    for (k, &t) in st.iter().enumerate() {
        assert!(t >= t0 - 1e-9 && t <= t1 + 1e-9);
        let i = first + k;
        same(t, est.t[i], "series t");
        let v = joint_part(&pattern.eval(t).v);
        for j in 0..6 {
            same(num(&s["series"]["torque"][k][j]), est.tau[i][j], "torque");
            same(num(&s["series"]["speed"][k][j]), v[j], "speed");
            same(
                num(&s["series"]["power"][k][j]),
                est.tau[i][j] * v[j],
                "power",
            );
        }
    }
    // Forces at 50 Hz over the whole walk, four points of two components.
    let ft = nums(&s["forces"]["t"]);
    assert_eq!(
        ft.len(),
        (pattern.duration() * 50.0 + 1e-9).floor() as usize + 1
    );
    let f0 = &s["forces"]["f"][0];
    assert_eq!(f0.as_array().unwrap().len(), 4);
    same(num(&f0[0][1]), est.forces[0][0][1], "heel_r fz at 0");
    // One fit per joint, one entry per motor.
    let fit = s["fit"].as_array().unwrap();
    assert_eq!(fit.len(), 6);
    assert!(
        fit.iter()
            .all(|f| f["motors"].as_array().unwrap().len() == motors().len())
    );
}

#[tokio::test]
async fn specs_simulated_equals_the_pipeline_run() {
    let addr = start(Limits::default()).await;
    let (given, walk) = other_walk();
    let a = post(
        &addr,
        "/api/specs",
        &json!({ "walk": given, "simulate": true }),
    )
    .await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let s = a.json();
    let r = walkspec_pipeline::run(&inputs(walk)).unwrap();
    assert_eq!(s["simulated"], true);
    check_specs(&s["specs"], &r.specs.steady, "specs");
    check_specs(
        &s["estimate"],
        &r.estimate.as_ref().unwrap().specs.steady,
        "estimate",
    );
    same(
        num(&s["margin"]),
        r.pattern.search().steady.overall,
        "margin",
    );
    let walked = s["walked"].as_array().unwrap();
    let values = walkspec_pipeline::walked_values(&r.base_deviation, &r.tracking);
    assert_eq!(walked.len(), walkspec_pipeline::WALKED.len());
    for ((w, f), v) in walked.iter().zip(walkspec_pipeline::WALKED).zip(values) {
        assert_eq!(w["name"], f.name);
        same(num(&w["value"]), v, f.name);
        assert_eq!(w["holds"], f.holds(v));
        assert_eq!(w["shown"], f.show(v));
    }
    // Simulated torques at the walk's sample rate over the steady window.
    let st = nums(&s["series"]["t"]);
    let (t0, t1) = r.steady_window;
    let expected = ((t1 - t0) * r.pattern.params().sample_rate).round() as usize + 1;
    assert_eq!(st.len(), expected);
    let i = r.simulation.t.iter().position(|&t| t == st[0]).unwrap();
    same(
        num(&s["series"]["torque"][0][1]),
        r.simulation.tau[i][1],
        "knee torque",
    );
}

#[tokio::test]
async fn bad_bodies_are_400_naming_the_field_and_the_server_goes_on() {
    let addr = start(Limits::default()).await;
    let cases: [(&str, &str, Option<&str>); 16] = [
        ("/api/plan", "", None),
        ("/api/plan", "not json", None),
        ("/api/plan", "[1, 2]", None),
        ("/api/plan", "3", None),
        ("/api/plan", r#"{"walk": [1]}"#, Some("walk")),
        (
            "/api/plan",
            r#"{"walk": {}, "simulate": true}"#,
            Some("simulate"),
        ),
        ("/api/plan", r#"{"walk": {"D_z": 0.5}}"#, Some("D_z")),
        ("/api/plan", r#"{"walk": {"T_c": "slow"}}"#, Some("T_c")),
        ("/api/plan", r#"{"walk": {"steps": 4.5}}"#, Some("steps")),
        (
            "/api/plan",
            r#"{"walk": {"search": {"grid": 1}}}"#,
            Some("search.grid"),
        ),
        (
            "/api/plan",
            r#"{"walk": {"search": {"gird": 7}}}"#,
            Some("search.gird"),
        ),
        ("/api/plan", r#"{"walk": {"H_ao": 1e999}}"#, None),
        ("/api/plan", r#"{"walk": {"q_b": 2.0}}"#, Some("q_b")),
        (
            "/api/specs",
            r#"{"walk": {"T_o": 0.95}}"#,
            Some("T_d, T_o, T_c"),
        ),
        ("/api/specs", r#"{"simulate": "yes"}"#, Some("simulate")),
        ("/api/specs", r#"{"walk": {"steps": 2}}"#, Some("steps")),
    ];
    for (path, body, field) in cases {
        let a = request(&addr, "POST", path, body.as_bytes()).await;
        assert_eq!(a.status, 400, "{path} {body}");
        assert_eq!(a.header("content-type"), Some("application/json"));
        let e = a.json();
        assert!(!e["error"].as_str().unwrap().is_empty(), "{body}");
        assert_eq!(e["field"], json!(field), "{body}: {}", e["error"]);
    }
    let ok = post(&addr, "/api/plan", &json!({})).await;
    assert_eq!(ok.status, 200);
}

#[tokio::test]
async fn a_body_over_the_limit_is_400_saying_the_limit() {
    let addr = start(Limits::default()).await;
    let big = format!(r#"{{"walk": {{"pad": "{}"}}}}"#, "x".repeat(70 * 1024));
    let a = request(&addr, "POST", "/api/specs", big.as_bytes()).await;
    assert_eq!(a.status, 400);
    let e = a.json()["error"].as_str().unwrap().to_string();
    assert!(e.contains("65536 bytes (64 KiB)"), "{e}");
    let ok = request(&addr, "GET", "/api/defaults", b"").await;
    assert_eq!(ok.status, 200);
}

#[tokio::test]
async fn a_computation_over_the_time_limit_is_503() {
    let limits = Limits {
        request_time: Duration::from_millis(1),
        ..Limits::default()
    };
    let addr = start(limits).await;
    let a = post(&addr, "/api/specs", &json!({"simulate": true})).await;
    assert_eq!(a.status, 503);
    assert!(a.json()["error"].as_str().unwrap().contains("time limit"));
    let ok = request(&addr, "GET", "/api/defaults", b"").await;
    assert_eq!(ok.status, 200);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fifty_concurrent_estimates_agree_and_the_server_goes_on() {
    let addr = start(Limits::default()).await;
    let started = Instant::now();
    let jobs: Vec<_> = (0..50)
        .map(|_| {
            let addr = addr.clone();
            tokio::spawn(async move {
                post(&addr, "/api/specs", &json!({"walk": {"H_ao": 0.16}})).await
            })
        })
        .collect();
    let mut bodies = Vec::new();
    for j in jobs {
        let a = j.await.expect("task");
        assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
        bodies.push(a.body);
    }
    eprintln!("50 concurrent estimates: {:.2?}", started.elapsed());
    assert!(bodies.iter().all(|b| *b == bodies[0]));
    let a = post(&addr, "/api/specs", &json!({"walk": {"H_ao": 0.16}})).await;
    assert_eq!(a.status, 200);
    assert_eq!(a.body, bodies[0]);
}

#[tokio::test]
async fn walks_beyond_the_servers_size_limits_are_400_naming_the_field() {
    let addr = start(Limits::default()).await;
    for (walk, field) in [
        (json!({"steps": 41}), "steps"),
        (json!({"sample_rate": 2000.0}), "sample_rate"),
    ] {
        let a = post(&addr, "/api/specs", &json!({ "walk": walk })).await;
        assert_eq!(a.status, 400, "{walk}");
        let body = a.json();
        assert_eq!(body["field"], field, "{body}");
        assert!(
            body["error"].as_str().unwrap().contains("at most"),
            "{body}"
        );
    }
    // At the limits the walk is served.
    let a = post(&addr, "/api/plan", &json!({"walk": {"steps": 40}})).await;
    assert_eq!(a.status, 200);
}

#[tokio::test]
async fn requests_beyond_the_computation_slots_wait_and_are_served() {
    // One slot: eight concurrent estimates run one after the other, all answered.
    let limits = Limits {
        computations: 1,
        ..Limits::default()
    };
    let addr = start(limits).await;
    let body = json!({"walk": {"H_ao": 0.17}});
    let tasks: Vec<_> = (0..8)
        .map(|_| {
            let (addr, body) = (addr.clone(), body.clone());
            tokio::spawn(async move { post(&addr, "/api/specs", &body).await })
        })
        .collect();
    let mut answers = Vec::new();
    for t in tasks {
        let a = t.await.unwrap();
        assert_eq!(a.status, 200);
        answers.push(a.body);
    }
    assert!(answers.windows(2).all(|w| w[0] == w[1]));
}
