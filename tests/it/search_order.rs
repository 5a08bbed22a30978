//! The order search (issue 28, tools/order_search.py): its score on synthetic tables (0 for a
//! trot everywhere, 1 for the paper's order, the worst member counting), a killed study that
//! resumes with its trials, and two workers sharing one study on a real PostgreSQL server. Need
//! python3 with `pip install optuna psycopg2-binary` and PostgreSQL's server binaries
//! (`apt-get install postgresql`); .ci/run installs them, and without them the tests fail saying
//! what is missing rather than passing unchecked.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn python() -> String {
    std::env::var("QUADGAIT_PYTHON").unwrap_or_else(|_| "python3".into())
}

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/order_search.py")
}

/// A search call at a hundredth of the stages' durations, in `dir`.
fn search_command(dir: &Path, storage: &str, args: &[&str]) -> Command {
    let mut c = Command::new(python());
    c.arg(script())
        .args([
            "--storage",
            storage,
            "--quadgait",
            env!("CARGO_BIN_EXE_quadgait"),
        ])
        .args(["--time-scale", "0.01", "--jobs", "1", "--work", "work"])
        .args(args)
        .current_dir(dir);
    c
}

fn run_ok(mut c: Command) -> String {
    let out = c.output().unwrap_or_else(|e| {
        panic!(
            "cannot run {} ({e}): the order search needs python3 with optuna",
            python()
        )
    });
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the order search failed: {stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The study's trial count and the Markdown rows of its report (trial number and choices).
fn report(dir: &Path, storage: &str) -> (usize, Vec<String>) {
    let text = run_ok(search_command(dir, storage, &["--report"]));
    let count = text
        .lines()
        .find_map(|l| l.strip_prefix("study 'order-sh': "))
        .and_then(|l| l.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no trial count in {text}"));
    let rows = text
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains("com_x_mm="))
        .map(str::to_owned)
        .collect();
    (count, rows)
}

/// `--score-table` of a table with the rows `(member, θ', frac_walk, frac_trot)`.
fn score(rows: &[(u32, f64, f64, f64)]) -> (f64, f64) {
    let dir = tempfile::tempdir().expect("tmp");
    let mut csv = String::from("theta_deg,controller.start_seed,frac_walk,frac_trot,fell\n");
    for (m, th, w, t) in rows {
        csv += &format!("{th},{m},{w},{t},0\n");
    }
    let table = dir.path().join("sweep.csv");
    std::fs::write(&table, csv).expect("write");
    let mut c = Command::new(python());
    c.arg(script())
        .args(["--score-table", table.to_str().expect("utf-8")]);
    c.args(["--low", "0.4,0.6", "--high", "1.4,1.6"]);
    let out = run_ok(c);
    let field = |name: &str| -> f64 {
        let words: Vec<&str> = out.split_whitespace().collect();
        let at = words.iter().position(|w| *w == name).expect(name);
        words[at + 1].parse().expect("a number")
    };
    (field("order"), field("reverse"))
}

fn band(member: u32, low: (f64, f64), high: (f64, f64)) -> Vec<(u32, f64, f64, f64)> {
    vec![
        (member, 0.4, low.0, low.1),
        (member, 0.6, low.0, low.1),
        (member, 1.4, high.0, high.1),
        (member, 1.6, high.0, high.1),
    ]
}

#[test]
fn the_order_score_is_0_for_trot_everywhere_and_1_for_the_papers_order() {
    let trot_everywhere = band(0, (0.0, 1.0), (0.0, 1.0));
    assert_eq!(score(&trot_everywhere), (0.0, 0.0));
    let papers_order = band(0, (1.0, 0.0), (0.0, 1.0));
    assert_eq!(score(&papers_order), (1.0, 0.0));
    let reversed = band(0, (0.0, 1.0), (1.0, 0.0));
    assert_eq!(score(&reversed), (0.0, 1.0));
    // A share, not a yes/no: half the low band's cycles walk.
    let half = band(0, (0.5, 0.5), (0.0, 1.0));
    assert_eq!(score(&half).0, 0.5);
    // The worst member counts: one of two members trots everywhere.
    let mut ensemble = band(0, (1.0, 0.0), (0.0, 1.0));
    ensemble.extend(band(1, (0.0, 1.0), (0.0, 1.0)));
    assert_eq!(score(&ensemble).0, 0.0);
}

#[test]
fn a_killed_order_search_resumes_with_its_trials() {
    let dir = tempfile::tempdir().expect("tmp");
    let storage = "order.db";
    // The study is made once before any worker starts (two processes making a storage's tables
    // at once race: Optuna's advice, and the search's documented start).
    assert_eq!(report(dir.path(), storage).0, 0);
    let mut worker = search_command(dir.path(), storage, &["--trials", "500"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawns");
    // Polled until three trials are in the study (a condition, not a sleep); bounded.
    let deadline = Instant::now() + Duration::from_secs(300);
    let before = loop {
        assert!(Instant::now() < deadline, "no three trials within 300 s");
        // A read while the worker writes may find the file locked: tried again next round.
        let reading = search_command(dir.path(), storage, &["--report"]).output();
        if let Some(out) = reading.ok().filter(|o| o.status.success()) {
            let text = String::from_utf8_lossy(&out.stdout);
            let rows: Vec<String> = text
                .lines()
                .filter(|l| l.starts_with("| ") && l.contains("com_x_mm="))
                .map(str::to_owned)
                .collect();
            if rows.len() >= 3 {
                break rows;
            }
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    worker.kill().expect("SIGKILL");
    worker.wait().expect("reaped");
    run_ok(search_command(dir.path(), storage, &["--trials", "2"]));
    let (after_n, after) = report(dir.path(), storage);
    for row in &before {
        assert!(
            after.contains(row),
            "a trial before the kill is lost: {row}"
        );
    }
    assert!(
        after_n >= before.len() + 2,
        "{after_n} trials after resuming"
    );
}

/// A PostgreSQL server in `dir`, listening on a Unix socket there only, stopped on drop.
struct Postgres {
    data: PathBuf,
    bin: PathBuf,
    user: Option<&'static str>,
}

impl Postgres {
    fn start(dir: &Path) -> Postgres {
        let bin = std::fs::read_dir("/usr/lib/postgresql")
            .ok()
            .and_then(|d| d.filter_map(Result::ok).map(|e| e.path().join("bin")).max())
            .filter(|b| b.join("initdb").is_file())
            .expect("PostgreSQL's server is not installed: apt-get install postgresql");
        // initdb refuses root; as root the server runs as the package's `postgres` user.
        let user = (std::env::var("USER").as_deref() == Ok("root")
            || Command::new("id")
                .arg("-u")
                .output()
                .is_ok_and(|o| o.stdout == b"0\n"))
        .then_some("postgres");
        let data = dir.join("pg");
        std::fs::create_dir(&data).expect("mkdir");
        if let Some(u) = user {
            let ok = Command::new("chown")
                .args([u, data.to_str().expect("utf-8")])
                .status();
            assert!(ok.is_ok_and(|s| s.success()), "chown {u}");
        }
        let pg = Postgres { data, bin, user };
        pg.run("initdb", &["-D", pg.path(), "-A", "trust", "-U", "optuna"]);
        let opts = format!("-k {} -c listen_addresses=''", pg.path());
        pg.run(
            "pg_ctl",
            &["-D", pg.path(), "-o", &opts, "-w", "-l", &pg.log(), "start"],
        );
        pg.run("createdb", &["-h", pg.path(), "-U", "optuna", "order"]);
        pg
    }

    fn path(&self) -> &str {
        self.data.to_str().expect("utf-8")
    }

    fn log(&self) -> String {
        format!("{}/server.log", self.path())
    }

    fn run(&self, tool: &str, args: &[&str]) {
        let exe = self.bin.join(tool);
        let mut c = match self.user {
            Some(u) => {
                let mut c = Command::new("runuser");
                c.args(["-u", u, "--"]).arg(&exe);
                c
            }
            None => Command::new(&exe),
        };
        let out = c.args(args).output().expect("runs");
        assert!(
            out.status.success(),
            "{tool}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }

    fn url(&self) -> String {
        format!("postgresql+psycopg2://optuna@/order?host={}", self.path())
    }
}

impl Drop for Postgres {
    fn drop(&mut self) {
        let exe = self.bin.join("pg_ctl");
        let mut c = match self.user {
            Some(u) => {
                let mut c = Command::new("runuser");
                c.args(["-u", u, "--"]).arg(exe);
                c
            }
            None => Command::new(exe),
        };
        let _ = c.args(["-D", self.path(), "-m", "fast", "stop"]).output();
    }
}

fn spawn_worker(dir: &Path, url: &str, seed: &str) -> Child {
    search_command(dir, url, &["--trials", "3", "--seed", seed])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns a worker")
}

#[test]
fn two_workers_share_one_study_on_a_postgresql_server() {
    let dir = tempfile::tempdir().expect("tmp");
    let pg = Postgres::start(dir.path());
    let url = pg.url();
    assert_eq!(
        report(dir.path(), &url).0,
        0,
        "the study is made before the workers start"
    );
    let workers = [
        spawn_worker(dir.path(), &url, "1"),
        spawn_worker(dir.path(), &url, "2"),
    ];
    for w in workers {
        let out = w.wait_with_output().expect("waits");
        assert!(
            out.status.success(),
            "a worker failed (is psycopg2 installed? pip install psycopg2-binary): {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let (n, rows) = report(dir.path(), &url);
    assert_eq!(n, 6, "both workers' trials are in the one study");
    let distinct: std::collections::BTreeSet<&String> = rows.iter().collect();
    assert_eq!(distinct.len(), rows.len(), "no trial was run twice");
}
