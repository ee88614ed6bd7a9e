//! Connection URLs and the thin wrapper over rust-mavlink's connection.

use std::time::Duration;

use mavlink::dialects::ardupilotmega::MavMessage;
use mavlink::error::MessageReadError;
use mavlink::{MavConnection, MavHeader};

use crate::error::MavlinkError;

/// The dialect every srdrone link speaks (ArduPilotMega includes common).
pub type Msg = MavMessage;

/// A parsed connection URL.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LinkUrl {
    /// Listen on a UDP address; reply to the last sender (`udpin:0.0.0.0:14540`).
    UdpIn(String),
    /// Send to a UDP address; receive replies on the same socket (`udpout:127.0.0.1:14540`).
    UdpOut(String),
    /// Connect to a TCP server (`tcpout:127.0.0.1:5760`).
    TcpOut(String),
    /// Listen for one TCP client (`tcpin:0.0.0.0:5760`).
    TcpIn(String),
    /// A serial port and baud rate (`serial:/dev/ttyACM0:57600`).
    Serial {
        /// Device path.
        port: String,
        /// Baud rate.
        baud: u32,
    },
}

impl LinkUrl {
    /// Parses a URL as PX4, MAVSDK and QGroundControl write it (`udpin:`,
    /// `udpout:`, `tcpout:`, `tcpin:`, `serial:`; MAVSDK's `udpin://` form is accepted too).
    pub fn parse(url: &str) -> Result<LinkUrl, MavlinkError> {
        let bad = |why: &str| MavlinkError::BadUrl {
            url: url.to_string(),
            reason: why.to_string(),
        };
        let (scheme, rest) = url
            .split_once(':')
            .ok_or_else(|| bad("expected SCHEME:ADDRESS, e.g. udpin:0.0.0.0:14540"))?;
        let rest = rest.strip_prefix("//").unwrap_or(rest);
        let host_port = |rest: &str| -> Result<String, MavlinkError> {
            let (host, port) = rest
                .rsplit_once(':')
                .ok_or_else(|| bad("expected HOST:PORT after the scheme"))?;
            if host.is_empty() {
                return Err(bad("empty host"));
            }
            port.parse::<u16>()
                .map_err(|_| bad(&format!("port `{port}` is not a number in 0..=65535")))?;
            Ok(format!("{host}:{port}"))
        };
        match scheme {
            "udpin" | "udp" => Ok(LinkUrl::UdpIn(host_port(rest)?)),
            "udpout" => Ok(LinkUrl::UdpOut(host_port(rest)?)),
            "tcpout" | "tcp" => Ok(LinkUrl::TcpOut(host_port(rest)?)),
            "tcpin" => Ok(LinkUrl::TcpIn(host_port(rest)?)),
            "serial" => {
                let (port, baud) = rest
                    .rsplit_once(':')
                    .ok_or_else(|| bad("expected serial:PORT:BAUD"))?;
                let baud = baud
                    .parse::<u32>()
                    .map_err(|_| bad(&format!("baud rate `{baud}` is not a number")))?;
                Ok(LinkUrl::Serial {
                    port: port.to_string(),
                    baud,
                })
            }
            other => Err(bad(&format!(
                "unknown scheme `{other}` (use udpin, udpout, tcpout, tcpin or serial)"
            ))),
        }
    }

    /// The address string rust-mavlink understands.
    pub fn to_mavlink(&self) -> String {
        match self {
            LinkUrl::UdpIn(a) => format!("udpin:{a}"),
            LinkUrl::UdpOut(a) => format!("udpout:{a}"),
            LinkUrl::TcpOut(a) => format!("tcpout:{a}"),
            LinkUrl::TcpIn(a) => format!("tcpin:{a}"),
            LinkUrl::Serial { port, baud } => format!("serial:{port}:{baud}"),
        }
    }
}

impl std::fmt::Display for LinkUrl {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.to_mavlink())
    }
}

/// An open MAVLink link (any transport), sending as one system/component.
pub struct Link {
    conn: mavlink::Connection<Msg>,
    header: MavHeader,
    url: LinkUrl,
}

/// What one non-blocking receive gave.
#[derive(Debug)]
pub enum Received {
    /// A message.
    Message(MavHeader, Box<Msg>),
    /// Nothing waiting.
    Nothing,
    /// A frame that did not parse (bad CRC, unknown id, bad enum value …).
    Bad(String),
    /// The transport failed or closed.
    Closed(String),
}

impl Link {
    /// Opens `url`, sending as `system_id`/`component_id`.
    pub fn open(url: &LinkUrl, system_id: u8, component_id: u8) -> Result<Link, MavlinkError> {
        let conn = mavlink::connect::<Msg>(&url.to_mavlink()).map_err(|e| MavlinkError::Io {
            url: url.to_string(),
            reason: e.to_string(),
        })?;
        Ok(Link {
            conn,
            header: MavHeader {
                system_id: system_id as u32,
                component_id,
                sequence: 0,
            },
            url: url.clone(),
        })
    }

    /// The URL.
    pub fn url(&self) -> &LinkUrl {
        &self.url
    }

    /// Sends one message (a udpin link that has heard no one yet drops it).
    pub fn send(&self, msg: &Msg) -> Result<(), String> {
        self.conn
            .send(&self.header, msg)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    /// Receives one message without blocking.
    pub fn try_recv(&self) -> Received {
        match self.conn.try_recv() {
            Ok((h, m)) => Received::Message(h, Box::new(m)),
            Err(MessageReadError::Io(e))
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                Received::Nothing
            }
            Err(MessageReadError::Io(e))
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::UnexpectedEof | std::io::ErrorKind::InvalidData
                ) =>
            {
                Received::Bad(e.to_string())
            }
            Err(MessageReadError::Io(e)) => Received::Closed(e.to_string()),
            Err(e) => Received::Bad(e.to_string()),
        }
    }
}

/// How long the I/O threads sleep when nothing is waiting.
pub const IDLE_SLEEP: Duration = Duration::from_millis(2);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_urls() {
        assert_eq!(
            LinkUrl::parse("udpin:0.0.0.0:14540").unwrap(),
            LinkUrl::UdpIn("0.0.0.0:14540".into())
        );
        assert_eq!(
            LinkUrl::parse("udpin://0.0.0.0:14540")
                .unwrap()
                .to_mavlink(),
            "udpin:0.0.0.0:14540"
        );
        assert_eq!(
            LinkUrl::parse("serial:/dev/ttyACM0:57600").unwrap(),
            LinkUrl::Serial {
                port: "/dev/ttyACM0".into(),
                baud: 57600
            }
        );
        for bad in [
            "",
            "udpin",
            "ftp:1.2.3.4:5",
            "udpin:host:notaport",
            "udpin::5",
            "serial:/dev/x:fast",
        ] {
            let e = LinkUrl::parse(bad).unwrap_err().to_string();
            assert!(e.contains("bad MAVLink URL"), "{bad}: {e}");
        }
    }

    #[test]
    fn a_missing_serial_port_is_a_clear_error() {
        let url = LinkUrl::parse("serial:/dev/srdrone-no-such-tty:57600").unwrap();
        let e = Link::open(&url, 1, 1).err().unwrap().to_string();
        assert!(e.contains("serial:/dev/srdrone-no-such-tty:57600"), "{e}");
    }
}
