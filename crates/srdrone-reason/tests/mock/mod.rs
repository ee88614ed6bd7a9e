//! A small OpenAI-compatible HTTP server on 127.0.0.1 for the tests: real
//! sockets, scripted responses, captured requests.

#![allow(dead_code)]

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::Duration;

use serde_json::{json, Value};

/// One scripted response.
#[derive(Clone)]
pub enum Reply {
    /// HTTP status, extra headers, body.
    Http(u16, Vec<(String, String)>, String),
    /// Raw bytes written as they are, then the connection is closed.
    Raw(Vec<u8>),
    /// Wait, then send the inner reply.
    Slow(Duration, Box<Reply>),
}

impl Reply {
    /// A 200 chat completion whose message content is `content`.
    pub fn content(content: &str) -> Reply {
        Reply::content_with(content, "stop")
    }

    /// A 200 chat completion with a finish reason.
    pub fn content_with(content: &str, finish: &str) -> Reply {
        let body = json!({
            "id": "chatcmpl-test",
            "object": "chat.completion",
            "model": "mock",
            "choices": [{"index": 0, "message": {"role": "assistant", "content": content},
                         "finish_reason": finish}],
            "usage": {"prompt_tokens": 100, "completion_tokens": 20, "total_tokens": 120}
        });
        Reply::Http(200, vec![], body.to_string())
    }

    /// A 200 whose content is `value` as JSON text.
    pub fn json(value: &Value) -> Reply {
        Reply::content(&value.to_string())
    }

    /// An error status with a body.
    pub fn status(code: u16, body: &str) -> Reply {
        Reply::Http(code, vec![], body.to_string())
    }
}

/// One captured request.
#[derive(Debug, Clone)]
pub struct Captured {
    /// Request line, e.g. `POST /v1/chat/completions HTTP/1.1`.
    pub line: String,
    /// Headers (lower-case names).
    pub headers: Vec<(String, String)>,
    /// Body parsed as JSON (Null when not JSON).
    pub body: Value,
}

impl Captured {
    /// The header `name` (lower case).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// Content of the last message.
    pub fn last_message(&self) -> String {
        self.body["messages"]
            .as_array()
            .and_then(|m| m.last())
            .and_then(|m| m["content"].as_str())
            .unwrap_or("")
            .to_string()
    }
}

/// The server handle.
pub struct MockServer {
    /// `http://127.0.0.1:PORT/v1`.
    pub base: String,
    script: Arc<Mutex<VecDeque<Reply>>>,
    captured: Arc<Mutex<Vec<Captured>>>,
    max_in_flight: Arc<AtomicUsize>,
}

impl MockServer {
    /// Starts a server answering with `script` in order (then 500s).
    pub fn start(script: Vec<Reply>) -> MockServer {
        let listener = TcpListener::bind("127.0.0.1:0").expect("bind loopback");
        let port = listener.local_addr().unwrap().port();
        let script = Arc::new(Mutex::new(VecDeque::from(script)));
        let captured = Arc::new(Mutex::new(Vec::new()));
        let in_flight = Arc::new(AtomicUsize::new(0));
        let max_in_flight = Arc::new(AtomicUsize::new(0));
        {
            let (script, captured) = (script.clone(), captured.clone());
            let (in_flight, max_in_flight) = (in_flight.clone(), max_in_flight.clone());
            thread::spawn(move || {
                for stream in listener.incoming() {
                    let Ok(stream) = stream else { continue };
                    let (script, captured) = (script.clone(), captured.clone());
                    let (in_flight, max_in_flight) = (in_flight.clone(), max_in_flight.clone());
                    thread::spawn(move || {
                        let _ = serve(stream, &script, &captured, &in_flight, &max_in_flight);
                    });
                }
            });
        }
        MockServer {
            base: format!("http://127.0.0.1:{port}/v1"),
            script,
            captured,
            max_in_flight,
        }
    }

    /// Requests received so far.
    pub fn requests(&self) -> Vec<Captured> {
        self.captured.lock().unwrap().clone()
    }

    /// Scripted replies not used yet.
    pub fn remaining(&self) -> usize {
        self.script.lock().unwrap().len()
    }

    /// Most connections served at the same time.
    pub fn max_in_flight(&self) -> usize {
        self.max_in_flight.load(Ordering::SeqCst)
    }
}

fn serve(
    stream: TcpStream,
    script: &Mutex<VecDeque<Reply>>,
    captured: &Mutex<Vec<Captured>>,
    in_flight: &AtomicUsize,
    max_in_flight: &AtomicUsize,
) -> std::io::Result<()> {
    stream.set_read_timeout(Some(Duration::from_secs(5)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut line = String::new();
    reader.read_line(&mut line)?;
    let mut headers = Vec::new();
    loop {
        let mut h = String::new();
        reader.read_line(&mut h)?;
        let h = h.trim_end();
        if h.is_empty() {
            break;
        }
        if let Some((n, v)) = h.split_once(':') {
            headers.push((n.trim().to_lowercase(), v.trim().to_string()));
        }
    }
    let len: usize = headers
        .iter()
        .find(|(n, _)| n == "content-length")
        .and_then(|(_, v)| v.parse().ok())
        .unwrap_or(0);
    let mut body = vec![0u8; len];
    reader.read_exact(&mut body)?;
    let body: Value = serde_json::from_slice(&body).unwrap_or(Value::Null);
    let reply = script.lock().unwrap().pop_front();
    captured.lock().unwrap().push(Captured {
        line: line.trim_end().to_string(),
        headers,
        body,
    });
    let reply = reply.unwrap_or_else(|| Reply::status(500, "{\"error\":\"script exhausted\"}"));
    // Requests being answered at once: counted from the full request to
    // just before the reply is written (the client cannot have received it).
    let now = in_flight.fetch_add(1, Ordering::SeqCst) + 1;
    max_in_flight.fetch_max(now, Ordering::SeqCst);
    let reply = match reply {
        Reply::Slow(d, inner) => {
            thread::sleep(d);
            *inner
        }
        other => other,
    };
    in_flight.fetch_sub(1, Ordering::SeqCst);
    write_reply(stream, reply)
}

fn write_reply(mut stream: TcpStream, reply: Reply) -> std::io::Result<()> {
    match reply {
        Reply::Slow(d, inner) => {
            thread::sleep(d);
            write_reply(stream, *inner)
        }
        Reply::Raw(bytes) => {
            stream.write_all(&bytes)?;
            stream.flush()
        }
        Reply::Http(code, extra, body) => {
            let reason = match code {
                200 => "OK",
                400 => "Bad Request",
                401 => "Unauthorized",
                429 => "Too Many Requests",
                500 => "Internal Server Error",
                503 => "Service Unavailable",
                _ => "Status",
            };
            let mut head = format!(
                "HTTP/1.1 {code} {reason}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n",
                body.len()
            );
            for (n, v) in extra {
                head.push_str(&format!("{n}: {v}\r\n"));
            }
            head.push_str("\r\n");
            stream.write_all(head.as_bytes())?;
            stream.write_all(body.as_bytes())?;
            stream.flush()
        }
    }
}
