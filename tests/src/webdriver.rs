//! A headless Chromium driven through chromedriver over the plain W3C WebDriver
//! protocol (JSON over HTTP, with the `ureq` the workspace already has): enough
//! to open pages, run scripts, wait for conditions and take screenshots.

use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Chromium and chromedriver, from `ROTOR_CHROMIUM` / `ROTOR_CHROMEDRIVER` or
/// Debian's paths (`apt-get install chromium chromium-driver`).
pub fn browser_paths() -> Option<(PathBuf, PathBuf)> {
    let pick = |env: &str, default: &str| {
        let p = std::env::var_os(env)
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(default));
        p.is_file().then_some(p)
    };
    Some((
        pick("ROTOR_CHROMIUM", "/usr/bin/chromium")?,
        pick("ROTOR_CHROMEDRIVER", "/usr/bin/chromedriver")?,
    ))
}

/// Whether a browser test may run: true when Chromium and chromedriver are
/// installed; else false with a message, or a failure when
/// `ROTOR_REQUIRE_BROWSER=1` (CI).
pub fn browser_tests_allowed() -> bool {
    let required = std::env::var("ROTOR_REQUIRE_BROWSER").is_ok_and(|v| v == "1");
    let found = browser_paths().is_some();
    assert!(
        found || !required,
        "ROTOR_REQUIRE_BROWSER=1 but chromium or chromedriver is missing \
         (apt-get install -y chromium chromium-driver)"
    );
    if !found {
        eprintln!(
            "skipped: needs /usr/bin/chromium and /usr/bin/chromedriver \
             (apt-get install -y chromium chromium-driver; ROTOR_REQUIRE_BROWSER=1 requires them)"
        );
    }
    found
}

/// One browser session: a chromedriver process and its Chromium with a fresh
/// profile; both end on drop.
pub struct Browser {
    driver: Child,
    base: String,
    agent: ureq::Agent,
    _profile: tempfile::TempDir,
}

impl Browser {
    /// Starts chromedriver on a free port and a headless Chromium session
    /// (`width`×`height` window).
    pub fn start(width: u32, height: u32) -> anyhow::Result<Browser> {
        let (chromium, driver) =
            browser_paths().ok_or_else(|| anyhow::anyhow!("chromium or chromedriver missing"))?;
        let port = std::net::TcpListener::bind("127.0.0.1:0")?
            .local_addr()?
            .port();
        let driver = Command::new(driver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()?;
        let profile = tempfile::tempdir()?;
        let agent: ureq::Agent = ureq::Agent::config_builder()
            .http_status_as_error(false)
            .timeout_global(Some(Duration::from_secs(60)))
            .build()
            .into();
        let mut b = Browser {
            driver,
            base: format!("http://127.0.0.1:{port}"),
            agent,
            _profile: profile,
        };
        let t0 = Instant::now();
        while b.call("GET", "/status", None).map(|v| v["ready"] == true) != Ok(true) {
            anyhow::ensure!(
                t0.elapsed() < Duration::from_secs(20),
                "chromedriver did not start"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
        let args = [
            "--headless".to_string(),
            "--no-sandbox".into(),
            "--disable-gpu".into(),
            "--disable-background-networking".into(),
            "--disable-component-update".into(),
            "--disable-sync".into(),
            "--disable-quic".into(),
            "--no-first-run".into(),
            "--disable-dev-shm-usage".into(),
            format!("--window-size={width},{height}"),
            format!("--user-data-dir={}", b._profile.path().display()),
        ];
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": chromium, "args": args}
        }}});
        let s = b
            .call("POST", "/session", Some(caps))
            .map_err(|e| anyhow::anyhow!("new session: {e}"))?;
        let id = s["sessionId"]
            .as_str()
            .ok_or_else(|| anyhow::anyhow!("no session id in {s}"))?;
        b.base = format!("{}/session/{id}", b.base);
        Ok(b)
    }

    /// One WebDriver command: its `value`, or the error's message.
    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Result<Value, String> {
        let url = format!("{}{path}", self.base);
        let r = match (method, body) {
            ("GET", _) => self.agent.get(&url).call(),
            ("DELETE", _) => self.agent.delete(&url).call(),
            (_, b) => self.agent.post(&url).send_json(b.unwrap_or(json!({}))),
        };
        let mut r = r.map_err(|e| e.to_string())?;
        let ok = r.status().is_success();
        let v: Value = r
            .body_mut()
            .with_config()
            .limit(64 << 20)
            .read_json()
            .map_err(|e| e.to_string())?;
        if ok {
            Ok(v["value"].clone())
        } else {
            Err(format!(
                "{}: {}",
                v["value"]["error"], v["value"]["message"]
            ))
        }
    }

    /// Opens `url` and waits for its load.
    pub fn goto(&self, url: &str) {
        self.call("POST", "/url", Some(json!({ "url": url })))
            .unwrap_or_else(|e| panic!("open {url}: {e}"));
    }

    /// Runs `script` (a function body; `arguments[i]` are `args`) in the page.
    pub fn exec(&self, script: &str, args: Value) -> Value {
        self.call(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": args})),
        )
        .unwrap_or_else(|e| panic!("script {script:?}: {e}"))
    }

    /// Runs `script` until it returns something other than null or false, and
    /// returns that (panics after `timeout` with `what`).
    pub fn wait_for(&self, what: &str, script: &str, timeout: Duration) -> Value {
        let t0 = Instant::now();
        loop {
            let v = self.exec(script, json!([]));
            if !(v.is_null() || v == false) {
                return v;
            }
            assert!(t0.elapsed() < timeout, "not within {timeout:?}: {what}");
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Resizes the window.
    pub fn resize(&self, width: u32, height: u32) {
        self.call(
            "POST",
            "/window/rect",
            Some(json!({"width": width, "height": height})),
        )
        .unwrap_or_else(|e| panic!("resize: {e}"));
    }

    /// A PNG of the viewport, written to `path`.
    pub fn screenshot(&self, path: &Path) {
        let v = self
            .call("GET", "/screenshot", None)
            .unwrap_or_else(|e| panic!("screenshot: {e}"));
        let png = base64_decode(v.as_str().expect("base64 text"));
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d).unwrap();
        }
        std::fs::write(path, png).unwrap();
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.call("DELETE", "", None);
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

/// Standard base64 (RFC 4648, padding optional) to bytes; other characters are
/// skipped.
pub fn base64_decode(text: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let (mut acc, mut bits) = (0u32, 0);
    for v in text.bytes().filter_map(val) {
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_round_trips() {
        assert_eq!(super::base64_decode("aGVsbG8="), b"hello");
        assert_eq!(super::base64_decode("aGVsbG8h"), b"hello!");
        assert_eq!(super::base64_decode(""), b"");
    }
}
