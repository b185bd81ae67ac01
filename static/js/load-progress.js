// The wasm client's download, shown while it lasts: a <progress> over the game field with
// how much has arrived, then "Starting…" while the browser compiles it. Used by boot.js.
//
// The server sends the wasm precompressed (Content-Encoding br or gzip): Content-Length is
// then the compressed size while a stream yields decompressed bytes, so the server also
// says the decompressed size (X-Decoded-Length). The bar divides decompressed by
// decompressed, a true percentage, and names the size that crosses the network. Without
// either size it is indeterminate (it moves without claiming a fraction).

function megabytes(bytes) {
  return `${(bytes / 1e6).toFixed(1)} MB`;
}

// The indicator, laid over the upper part of the game field (which is blank until the game
// draws it, and the first thing in view: the status line under the field can be below the
// window's edge). Placed from the canvas's layout box; .game is its positioned parent.
export function progressIndicator(canvas, noun) {
  const box = document.createElement("div");
  box.className = "loading";
  box.id = "game-loading";
  const bar = document.createElement("progress");
  bar.setAttribute("aria-label", `Loading the ${noun}`);
  const amount = document.createElement("span");
  // The bar itself tells assistive technology the value; the text is for the eyes.
  amount.setAttribute("aria-hidden", "true");
  amount.textContent = "Downloading…";
  box.append(bar, amount);
  canvas.after(box);
  const place = () => {
    box.style.left = `${canvas.offsetLeft + canvas.offsetWidth / 2}px`;
    box.style.top = `${canvas.offsetTop + canvas.offsetHeight / 4}px`;
  };
  place();
  addEventListener("resize", place);
  return {
    // `loaded` and `total` in decompressed bytes, `wire` the bytes over the network; either
    // size may be null when it cannot be known (see above).
    downloaded(loaded, total, wire) {
      if (total) {
        bar.max = total;
        bar.value = Math.min(loaded, total);
        const percent = Math.floor((100 * Math.min(loaded, total)) / total);
        amount.textContent = wire ? `${percent} % of ${megabytes(wire)}` : `${percent} %`;
      } else {
        amount.textContent = "Downloading…";
      }
    },
    starting() {
      bar.removeAttribute("value"); // indeterminate: compiling has no measure
      amount.textContent = "Starting…";
    },
    remove() {
      removeEventListener("resize", place);
      box.remove();
    },
  };
}

// Fetches the wasm at `url` and returns the browser's own Response for wasm-bindgen's init
// (streaming compilation, and Chromium's cache of the compiled code, which it keeps only for
// a Response it fetched itself: a repeat visit then skips compiling), while a copy of the
// body (`clone()`) reports every chunk to `downloaded(loaded, total, wire)` and calls
// `finished()` after the last one.
export async function fetchWasm(url, downloaded, finished) {
  const response = await fetch(url);
  if (!response.ok) {
    throw new Error(`the server answered HTTP ${response.status} for the game's code`);
  }
  const encoding = (response.headers.get("Content-Encoding") || "identity").toLowerCase();
  const length = Number(response.headers.get("Content-Length")) || null;
  const decoded = Number(response.headers.get("X-Decoded-Length")) || null;
  const total = encoding === "identity" ? length : decoded;
  if (!response.body || typeof response.clone !== "function") {
    return response; // no streams: the bar stays indeterminate
  }
  const reader = response.clone().body.getReader();
  let loaded = 0;
  const count = async () => {
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      loaded += value.byteLength;
      downloaded(loaded, total, length);
    }
    finished();
  };
  // A failed copy only stops the bar; the compile reads the original and reports its own.
  count().catch(() => {});
  return response;
}
