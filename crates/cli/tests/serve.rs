//! `walkspec serve` as a user starts it: the real binary on a free port, its URL read from
//! the first line of its stdout, the API asked over HTTP, and `/api/specs` with
//! `simulate: true` checked against the `specs.csv` that `walkspec specs` writes for the same
//! walk file (every number the same f64).
#![cfg(feature = "serve")]

mod common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

use serde_json::Value;
use walkspec_gait::WalkParams;

/// A server process, killed (by its own handle) when dropped, so a failing test leaves
/// nothing running.
struct Server {
    child: Child,
    addr: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts `walkspec serve --port 0` and reads its URL line.
fn start() -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_walkspec"))
        .args(["serve", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("spawn walkspec serve");
    let mut line = String::new();
    BufReader::new(child.stdout.take().expect("stdout"))
        .read_line(&mut line)
        .expect("the URL line");
    let url = line
        .trim_end()
        .strip_prefix("walkspec serve: listening on http://")
        .and_then(|rest| rest.strip_suffix('/'))
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
        .to_string();
    let port: u16 = url.rsplit(':').next().unwrap().parse().expect("port");
    assert!(url.starts_with("127.0.0.1:") && port != 0, "{url}");
    Server { child, addr: url }
}

/// One HTTP/1.1 request with `Connection: close`: (status, body). The answers here carry a
/// Content-Length, so the body is everything after the head.
fn request(addr: &str, method: &str, path: &str, body: &str) -> (u16, String) {
    let mut s = TcpStream::connect(addr).expect("connect");
    write!(
        s,
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .expect("write");
    let mut raw = String::new();
    s.read_to_string(&mut raw).expect("read");
    let (head, body) = raw.split_once("\r\n\r\n").expect("head");
    let status = head.split(' ').nth(1).unwrap().parse().expect("status");
    assert!(!head.to_ascii_lowercase().contains("chunked"), "{head}");
    (status, body.to_string())
}

#[test]
fn serve_prints_its_url_and_answers_the_api() {
    let server = start();
    let (status, body) = request(&server.addr, "GET", "/api/defaults", "");
    assert_eq!(status, 200, "{body}");
    let d: Value = serde_json::from_str(&body).unwrap();
    assert_eq!(d["walk"]["D_s"], 0.5);
    assert!(!d["motors"].as_array().unwrap().is_empty());
    let (status, _) = request(&server.addr, "GET", "/", "");
    assert_eq!(status, 200);
}

#[test]
fn api_specs_simulated_equals_what_walkspec_specs_writes() {
    let mut walk = WalkParams::huang1999();
    walk.apex_height = 0.17;
    walk.lift_off_slope = 0.3;
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("walk.ron"), walk.to_ron_string()).unwrap();
    common::bin()
        .args(["specs", "--walk", "walk.ron", "--out", "out"])
        .current_dir(dir.path())
        .assert()
        .success();
    let csv = std::fs::read_to_string(dir.path().join("out/specs.csv")).unwrap();
    let server = start();
    let body = serde_json::json!({
        "walk": serde_json::to_value(&walk).unwrap(),
        "simulate": true,
    });
    let (status, answer) = request(&server.addr, "POST", "/api/specs", &body.to_string());
    assert_eq!(status, 200, "{answer}");
    let a: Value = serde_json::from_str(&answer).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "joint");
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 6);
    for (row, spec) in rows.iter().zip(a["specs"].as_array().unwrap()) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(spec["joint"], cells[0]);
        for (name, cell) in header.iter().zip(&cells).skip(1) {
            let want: f64 = cell.parse().unwrap();
            let got = spec[*name].as_f64().unwrap_or_else(|| panic!("{name}"));
            assert_eq!(got.to_bits(), want.to_bits(), "{} {name}", cells[0]);
        }
    }
}

#[test]
fn serve_refuses_a_missing_robot_file_before_listening() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::bin()
        .args(["serve", "--port", "0", "--robot", "missing.ron"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    common::assert_clean_error(&String::from_utf8_lossy(&out.stderr));
}
