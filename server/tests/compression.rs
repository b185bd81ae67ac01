//! The wasm bundle is served compressed (page weight): `build_wasm_bundle` writes a `.br`
//! and a `.gz` beside each file of `static/pkg`, and the static service sends the one the
//! browser accepts, labelled with its `Content-Encoding` and the original file's
//! `Content-Type`, and the file itself to a client that accepts neither. The bodies here
//! are stand-ins with distinct bytes, so the test shows which file was sent.

mod common;

use std::path::Path;

use common::Server;

const WASM: &[u8] = b"\0asm\x01\0\0\0 the raw module";
const WASM_BR: &[u8] = b"brotli bytes of the module";
const WASM_GZ: &[u8] = b"\x1f\x8b gzip bytes of the module";
const GLUE: &[u8] = b"export default function init() {}\n";
const GLUE_BR: &[u8] = b"brotli bytes of the glue";

/// A static directory laid out as the bundle is: the module and the JS glue with their
/// compressed siblings, and a stylesheet that has none.
fn static_dir(root: &Path) {
    let pkg = root.join("pkg");
    std::fs::create_dir_all(&pkg).unwrap();
    std::fs::create_dir_all(root.join("css")).unwrap();
    for (name, bytes) in [
        ("pkg/swarm_client_bg.wasm", WASM),
        ("pkg/swarm_client_bg.wasm.br", WASM_BR),
        ("pkg/swarm_client_bg.wasm.gz", WASM_GZ),
        ("pkg/swarm_client.js", GLUE),
        ("pkg/swarm_client.js.br", GLUE_BR),
        ("css/site.css", b"body {}\n"),
    ] {
        std::fs::write(root.join(name), bytes).unwrap();
    }
}

async fn get(server: &Server, path: &str, accept_encoding: Option<&str>) -> reqwest::Response {
    // reqwest is built without its decompression features: bodies arrive as sent.
    let mut request = reqwest::Client::new().get(server.url(path));
    if let Some(value) = accept_encoding {
        request = request.header("accept-encoding", value);
    }
    let response = request.send().await.unwrap();
    assert_eq!(response.status(), 200, "{path} with {accept_encoding:?}");
    response
}

fn header<'a>(response: &'a reqwest::Response, name: &str) -> Option<&'a str> {
    response.headers().get(name).map(|v| v.to_str().unwrap())
}

#[tokio::test]
async fn the_bundle_goes_out_compressed_to_browsers_that_accept_it() {
    let dir = tempfile::tempdir().unwrap();
    static_dir(dir.path());
    let server = Server::start_with_static(dir.path());
    let wasm = "/static/pkg/swarm_client_bg.wasm";

    // What Chromium sends: brotli is preferred over gzip.
    for (accept, encoding, body) in [
        ("br", "br", WASM_BR),
        ("gzip, deflate, br, zstd", "br", WASM_BR),
        ("gzip", "gzip", WASM_GZ),
        ("gzip;q=1, br;q=0.5", "gzip", WASM_GZ),
    ] {
        let response = get(&server, wasm, Some(accept)).await;
        assert_eq!(header(&response, "content-encoding"), Some(encoding), "{accept}");
        // WebAssembly.instantiateStreaming insists on this type.
        assert_eq!(header(&response, "content-type"), Some("application/wasm"), "{accept}");
        assert_eq!(header(&response, "vary"), Some("accept-encoding"), "{accept}");
        let decoded = WASM.len().to_string();
        assert_eq!(
            header(&response, "x-decoded-length"),
            Some(decoded.as_str()),
            "{accept}: the module's size as the page's stream counts it"
        );
        assert_eq!(response.bytes().await.unwrap(), body, "{accept}");
    }

    let glue = get(&server, "/static/pkg/swarm_client.js", Some("gzip, deflate, br")).await;
    assert_eq!(header(&glue, "content-encoding"), Some("br"));
    assert_eq!(header(&glue, "content-type"), Some("text/javascript"));
    assert_eq!(header(&glue, "x-decoded-length"), None, "only the module needs it");
    assert_eq!(glue.bytes().await.unwrap(), GLUE_BR);
}

#[tokio::test]
async fn a_client_that_accepts_no_compression_gets_the_file_itself() {
    let dir = tempfile::tempdir().unwrap();
    static_dir(dir.path());
    let server = Server::start_with_static(dir.path());
    for accept in [None, Some("identity"), Some("zstd")] {
        let response = get(&server, "/static/pkg/swarm_client_bg.wasm", accept).await;
        assert_eq!(header(&response, "content-encoding"), None, "{accept:?}");
        assert_eq!(
            header(&response, "content-type"),
            Some("application/wasm"),
            "{accept:?}"
        );
        assert_eq!(response.bytes().await.unwrap(), WASM, "{accept:?}");
    }
    // Only gzip accepted, and the glue has no .gz: the file itself.
    let glue = get(&server, "/static/pkg/swarm_client.js", Some("gzip")).await;
    assert_eq!(header(&glue, "content-encoding"), None);
    assert_eq!(glue.bytes().await.unwrap(), GLUE);
    // A file without compressed siblings is sent as it is, whatever the browser accepts.
    let css = get(&server, "/static/css/site.css", Some("gzip, deflate, br")).await;
    assert_eq!(header(&css, "content-encoding"), None);
    assert_eq!(header(&css, "content-type"), Some("text/css"));
    assert_eq!(css.bytes().await.unwrap(), &b"body {}\n"[..]);
}
