//! Repeat visits (issue 34): the pages name every static file by its content hash
//! (`/static/h/<hash>/…`, server/src/static_names.rs), served cached for a year and never
//! revalidated, the pages themselves `no-cache`; a changed file gets a new name at the
//! next start and its old name is a 404; the hashed module still goes out as its `.br`.

mod common;

use std::path::Path;

use common::Server;

const WASM: &[u8] = b"\0asm\x01\0\0\0 the raw module";
const WASM_BR: &[u8] = b"brotli bytes of the module";
const IMMUTABLE: &str = "public, max-age=31536000, immutable";

/// A static directory laid out as the repository's: the two bundles, the scripts, the
/// stylesheet and the favicon, with stand-in bytes.
fn static_dir(root: &Path) {
    for dir in ["pkg", "watch-pkg", "js", "css"] {
        std::fs::create_dir_all(root.join(dir)).unwrap();
    }
    for (name, bytes) in [
        ("pkg/swarm_client_bg.wasm", WASM),
        ("pkg/swarm_client_bg.wasm.br", WASM_BR),
        ("pkg/swarm_client.js", b"export default function init() {}\n"),
        ("watch-pkg/swarm_client_bg.wasm", b"\0asm\x01\0\0\0 the whole client"),
        ("watch-pkg/swarm_client.js", b"export default function init() {}\n"),
        ("js/play.js", b"import { boot } from \"./boot.js\";\n"),
        ("js/boot.js", b"export function boot() {}\n"),
        ("js/load-progress.js", b"\n"),
        ("js/trial-start.js", b"\n"),
        ("css/site.css", b"body {}\n"),
        ("favicon.svg", b"<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n"),
    ] {
        std::fs::write(root.join(name), bytes).unwrap();
    }
}

async fn get(server: &Server, path: &str) -> reqwest::Response {
    // reqwest is built without its decompression features: bodies arrive as sent.
    reqwest::Client::new()
        .get(server.url(path))
        .header("accept-encoding", "gzip, deflate, br")
        .send()
        .await
        .unwrap()
}

fn header<'a>(response: &'a reqwest::Response, name: &str) -> Option<&'a str> {
    response.headers().get(name).map(|v| v.to_str().unwrap())
}

/// The value of the first `attribute="…"` after `marker` in `html`.
fn attribute(html: &str, marker: &str, attribute: &str) -> String {
    let at = html.find(marker).unwrap_or_else(|| panic!("no {marker} in {html}"));
    let from = &html[at..];
    let start = from.find(&format!("{attribute}=\"")).unwrap() + attribute.len() + 2;
    from[start..start + from[start..].find('"').unwrap()].to_owned()
}

/// What the play page's head names, and that each is hashed: `/static/h/<16 hex>/<file>`.
struct Named {
    module: String,
    glue: String,
    css: String,
    favicon: String,
    play: String,
    boot: String,
}

async fn named(server: &Server) -> Named {
    let page = get(server, "/sandbox/varying-number").await;
    assert_eq!(page.status(), 200);
    assert_eq!(
        header(&page, "cache-control"),
        Some("no-cache"),
        "the page is asked for each time"
    );
    let html = page.text().await.unwrap();
    let named = Named {
        module: attribute(&html, r#"id="client-module""#, "href"),
        glue: attribute(&html, r#"id="client-glue""#, "href"),
        css: attribute(&html, r#"rel="stylesheet""#, "href"),
        favicon: attribute(&html, r#"rel="icon""#, "href"),
        play: attribute(&html, r#"<script type="module""#, "src"),
        boot: attribute(&html, r#"rel="modulepreload""#, "href"),
    };
    for (url, file) in [
        (&named.module, "pkg/swarm_client_bg.wasm"),
        (&named.glue, "pkg/swarm_client.js"),
        (&named.css, "css/site.css"),
        (&named.favicon, "favicon.svg"),
        (&named.play, "js/play.js"),
        (&named.boot, "js/boot.js"),
    ] {
        let hash = url
            .strip_prefix("/static/h/")
            .and_then(|rest| rest.strip_suffix(file))
            .and_then(|hash| hash.strip_suffix('/'))
            .unwrap_or_else(|| panic!("{url} is not {file} hashed"));
        assert!(hash.len() == 16 && hash.bytes().all(|b| b.is_ascii_hexdigit()), "{url}");
    }
    named
}

#[tokio::test]
async fn hashed_names_are_cached_for_a_year_and_a_changed_file_gets_a_new_one() {
    let dir = tempfile::tempdir().unwrap();
    static_dir(dir.path());
    let server = Server::start_with_static(dir.path());
    let before = named(&server).await;
    // The scripts' relative imports (`./boot.js`) resolve under the same hashed prefix.
    assert_eq!(
        before.play.rsplit_once('/').unwrap().0,
        before.boot.rsplit_once('/').unwrap().0
    );

    for url in [&before.glue, &before.css, &before.favicon, &before.play, &before.boot] {
        let response = get(&server, url).await;
        assert_eq!(response.status(), 200, "{url}");
        assert_eq!(header(&response, "cache-control"), Some(IMMUTABLE), "{url}");
    }
    let css = get(&server, &before.css).await;
    assert_eq!(header(&css, "content-type"), Some("text/css"));
    assert_eq!(css.bytes().await.unwrap(), &b"body {}\n"[..]);

    // The hashed module goes out as its .br, with its decoded size, cached for a year.
    let module = get(&server, &before.module).await;
    assert_eq!(module.status(), 200);
    assert_eq!(header(&module, "cache-control"), Some(IMMUTABLE));
    assert_eq!(header(&module, "content-encoding"), Some("br"));
    assert_eq!(header(&module, "content-type"), Some("application/wasm"));
    let decoded = WASM.len().to_string();
    assert_eq!(header(&module, "x-decoded-length"), Some(decoded.as_str()));
    assert_eq!(module.bytes().await.unwrap(), WASM_BR);

    // The unhashed names keep working, revalidated at each use.
    let plain = get(&server, "/static/pkg/swarm_client_bg.wasm").await;
    assert_eq!(plain.status(), 200);
    assert_eq!(header(&plain, "cache-control"), Some("no-cache"));
    assert_eq!(header(&plain, "content-encoding"), Some("br"));
    // A made-up hash names nothing.
    let wrong = before.css.replace(&before.css[10..26], "0123456789abcdef");
    assert_eq!(get(&server, &wrong).await.status(), 404, "{wrong}");

    // A deploy: the module changes; the next start gives it (and only it) a new name.
    const NEW_WASM: &[u8] = b"\0asm\x01\0\0\0 the module after a deploy";
    std::fs::write(dir.path().join("pkg/swarm_client_bg.wasm"), NEW_WASM).unwrap();
    std::fs::remove_file(dir.path().join("pkg/swarm_client_bg.wasm.br")).unwrap();
    let server = server.restart_with_args(&[]);
    let after = named(&server).await;
    assert_ne!(after.module, before.module, "the changed module has a new name");
    assert_ne!(after.glue, before.glue, "its bundle's glue too: one hash per bundle");
    assert_eq!(
        after.css, before.css,
        "an unchanged file keeps its name (and its cache)"
    );
    assert_eq!(after.play, before.play);
    assert_eq!(
        get(&server, &before.module).await.status(),
        404,
        "the old module's name is gone"
    );
    assert_eq!(get(&server, &before.glue).await.status(), 404);
    let module = get(&server, &after.module).await;
    assert_eq!(module.status(), 200);
    assert_eq!(header(&module, "cache-control"), Some(IMMUTABLE));
    assert_eq!(module.bytes().await.unwrap(), NEW_WASM);
}
