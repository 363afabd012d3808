// Refinery widgets for course pages. One script tag:
//
//   <script src="web/embed.js" defer></script>
//   <div data-refinery data-example="segments-at-5" data-angle="25" data-mode="lesson"></div>
//
// turns every <div data-refinery ...> into an independent live widget, and exposes
// window.Refinery = { ready, mount(element, options), refine(polyText, params), scan(),
// memoryBytes(which) }.
// Attributes are untrusted: they are validated and bounded here (sizes, same origin) and again
// by the engine (numeric ranges, names); a bad one shows an error inside that widget only.
(() => {
  "use strict";
  const script = document.currentScript;
  const base = new URL(".", script ? script.src : location.href); // .../web/
  const MAX_POLY = 1 << 20;          // bytes of .poly text
  const MAX_ATTR = 4096;             // any other attribute
  const OPTIONS = ["poly", "src", "example", "lesson", "angle", "area", "encroachment", "terminator",
    "shells", "queue", "interior", "range-restricted", "offcenter", "corner-lop", "mpw",
    "local-shells", "presplit", "no-steiner", "convex-hull", "budget",
    "step", "autoplay", "speed", "mode", "exercise", "questions", "panels", "editable", "height",
    "gpu"];

  // Loads the wasm-pack module `dir/name` (its `.js` glue and `_bg.wasm`) once; a failed load
  // is forgotten, so that the next call tries again. The wasm is fetched while the glue
  // module loads, not after it (streaming compile starts as its bytes arrive).
  function loader(dir, name) {
    let promise = null;
    const load = () => {
      if (!promise) {
        const bytes = fetch(new URL(`${dir}/${name}_bg.wasm`, base).href);
        bytes.catch(() => {}); // a failed fetch is reported by the glue's init, below
        promise = import(new URL(`${dir}/${name}.js`, base).href)
          .then(async (m) => {
            load.exports = await m.default({ module_or_path: bytes });
            return m;
          })
          .catch((e) => {
            promise = null;
            throw e;
          });
      }
      return promise;
    };
    load.exports = null; // the module's wasm exports (its memory) once loaded
    return load;
  }
  // The app (every widget).
  const engine = loader("pkg", "refinery_app");
  // The engine alone (`Refinery.refine`): its own module, about a twelfth of the app's,
  // loaded on the first call.
  const engineOnly = loader("pkg-engine", "refinery_engine_wasm");

  function showError(box, message) {
    let e = box.querySelector(".refinery-error");
    if (!e) {
      e = document.createElement("div");
      e.className = "refinery-error";
      e.setAttribute("role", "alert");
      e.style.cssText = "padding:.6em .8em;margin:.3em 0;border:1px solid #c33;background:#fff4f2;" +
        "color:#311;font:14px system-ui,sans-serif;white-space:pre-wrap";
      box.prepend(e);
    }
    e.textContent = "Refinery: " + message;
  }

  async function readOptions(el) {
    const o = {};
    for (const k of OPTIONS) {
      const v = el.getAttribute("data-" + k);
      if (v === null) continue;
      if (k !== "poly" && v.length > MAX_ATTR) throw new Error(`data-${k} is too long`);
      o[k] = v;
    }
    for (const a of el.getAttributeNames()) {
      if (a.startsWith("data-") && a !== "data-refinery" && !OPTIONS.includes(a.slice(5)))
        throw new Error(`unknown attribute ${a}`);
    }
    if (o.poly !== undefined && o.poly.length > MAX_POLY) throw new Error("data-poly is too large");
    if (o.src !== undefined) {
      const url = new URL(o.src, location.href);
      if (url.origin !== location.origin) throw new Error(`data-src must be on this site (${url.origin})`);
      const r = await fetch(url, { credentials: "same-origin" });
      if (!r.ok) throw new Error(`data-src: ${url.pathname}: HTTP ${r.status}`);
      const text = await r.text();
      if (text.length > MAX_POLY) throw new Error("data-src: the file is too large");
      o.poly = text;
      delete o.src;
    }
    return o;
  }

  /** A visible focus ring for keyboard users (the canvas draws none itself). */
  function focusStyle() {
    if (document.getElementById("refinery-focus-style")) return;
    const st = document.createElement("style");
    st.id = "refinery-focus-style";
    // !important: eframe sets the canvas's inline outline to none.
    st.textContent = ".refinery-canvas:focus-visible{outline:3px solid #1a73e8 !important;" +
      "outline-offset:2px}";
    document.head.appendChild(st);
  }

  // eframe focuses its hidden text input as it starts (then its canvas, on its frames, while
  // it has the focus): a widget that mounts must not take the focus from the page (the reader
  // may be tabbing or typing elsewhere; on a course page each widget in turn took it). While
  // widgets start, the reader's focus is followed (every focus but a starting widget's own
  // input), and when a widget has started with the focus in it, the focus goes back there.
  let readerFocus = null;
  const STARTING = "data-refinery-starting";
  const anyStarting = () => document.querySelector(`[${STARTING}]`) !== null;
  const isStartingInput = (n) => n && n.tagName === "INPUT" && !!n.closest(`[${STARTING}]`);
  document.addEventListener("focusin", (e) => {
    if (anyStarting() && !isStartingInput(e.target)) readerFocus = e.target;
  }, true);
  // The reader leaves the focus nowhere (a press on the page's background): nothing to give
  // back. (A widget's own moves of the focus, between its input and its canvas, are not the
  // reader's.)
  document.addEventListener("focusout", (e) => {
    if (anyStarting() && !e.relatedTarget && !(e.target.closest && e.target.closest(".refinery-widget"))) {
      readerFocus = null;
    }
  }, true);
  function startingFocus(el, on) {
    if (on) {
      if (!anyStarting()) readerFocus = document.activeElement;
      el.setAttribute(STARTING, "");
      return;
    }
    if (!el.hasAttribute(STARTING)) return;
    el.removeAttribute(STARTING);
    const a = document.activeElement;
    if (!a || !el.contains(a) || a === readerFocus) return;
    const back = readerFocus;
    if (back && back !== document.body && back.isConnected) back.focus({ preventScroll: true });
    // Nowhere to go back to, or it would not take the focus (disabled, hidden, inert).
    if (el.contains(document.activeElement) && document.activeElement !== back) {
      document.activeElement.blur();
    }
  }

  /** A widget takes the page's gestures (wheel, swipe, pinch) only while it is in use: after
   *  a tap or a click on it, or keyboard focus, until the user presses elsewhere on the page
   *  or the focus leaves it. Until then a swipe over it scrolls the page. */
  function engagement(el, canvas, handle) {
    let engaged = null;
    const set = (on) => {
      if (on === engaged) return;
      engaged = on;
      handle.set_engaged(on);
      canvas.style.touchAction = on ? "none" : "auto";
      el.toggleAttribute("data-engaged", on);
    };
    set(false);
    let down = null;
    canvas.addEventListener("pointerdown", (e) => { down = { x: e.clientX, y: e.clientY }; }, true);
    canvas.addEventListener("pointercancel", () => { down = null; }, true); // the page scrolled
    canvas.addEventListener("pointerup", (e) => {
      if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 12) set(true);
      down = null;
    }, true);
    canvas.addEventListener("keydown", () => set(true), true);
    // Tab leaves the widget (egui would keep it for its own focus order and trap the
    // keyboard in the page): the key never reaches eframe, the browser moves the focus.
    el.addEventListener("keydown", (e) => {
      if (e.key === "Tab" && !e.ctrlKey && !e.metaKey && !e.altKey) e.stopPropagation();
    }, true);
    document.addEventListener("pointerdown", (e) => { if (!el.contains(e.target)) set(false); }, true);
    el.addEventListener("focusout", (e) => {
      // Not when another widget's start takes the focus a moment (it comes back).
      if (isStartingInput(e.relatedTarget)) return;
      if (!e.relatedTarget || !el.contains(e.relatedTarget)) set(false);
    });
  }

  /** Mounts a widget into `el` with options (the data-* names, as strings or numbers). */
  async function mount(el, options) {
    const opts = Object.assign({}, options);
    let height = 480;
    if (opts.height !== undefined) {
      height = Number(String(opts.height).replace(/px$/, ""));
      if (!(height >= 100 && height <= 4000)) {
        showError(el, `height="${opts.height}": must be between 100 and 4000`);
        throw new Error("bad height");
      }
    }
    el.classList.add("refinery-widget");
    focusStyle();
    const canvas = document.createElement("canvas");
    canvas.className = "refinery-canvas";
    canvas.style.cssText = `display:block;width:100%;height:${height}px`;
    canvas.tabIndex = 0;
    el.appendChild(canvas);
    const m = await engine();
    const handle = new m.WebHandle();
    engagement(el, canvas, handle);
    const t0 = performance.now();
    startingFocus(el, true);
    try {
      await handle.start_with(canvas, JSON.stringify(opts));
      // eframe's hidden text input (for typing into egui) is no Tab stop of its own: Tab
      // reaches the canvas, and eframe moves the focus to the input when text is edited.
      for (const i of el.querySelectorAll("input")) i.tabIndex = -1;
    } catch (e) {
      canvas.remove();
      showError(el, String(e && e.message ? e.message : e));
      throw e;
    } finally {
      startingFocus(el, false);
    }
    const listeners = new Set();
    let timer = null;
    const widget = {
      element: el,
      startedMs: performance.now() - t0,
      state: () => JSON.parse(handle.state()),
      step: (n = 1) => handle.command(JSON.stringify({ step: n })),
      back: (n = 1) => handle.command(JSON.stringify({ back: n })),
      seek: (n) => handle.command(JSON.stringify({ seek: n })),
      run: () => handle.command(JSON.stringify({ run: true })),
      cancel: () => handle.command(JSON.stringify({ cancel: true })),
      reset: () => handle.command(JSON.stringify({ reset: true })),
      play: (on = true) => handle.command(JSON.stringify({ play: !!on })),
      setPslg: (polyText) => handle.command(JSON.stringify({ poly: String(polyText) })),
      setParams: (o) => handle.command(JSON.stringify({ options: o })),
      /** Exercise mode: answers the question waiting with `{x, y}`, `{segment: [a, b]}`
       *  (vertex ids), `"accept"` or `"reject"`; the result is in `state().exercise.last`. */
      answer: (value) => handle.command(JSON.stringify({ answer: value })),
      /** A self-contained animated SVG of steps `fromStep`..`toStep` (no script; one group
       *  `data-step` per frame, drawing only what changed). */
      animationSvg: (fromStep, toStep) => handle.animation_svg(Number(fromStep), Number(toStep)),
      /** Calls `fn({step, kind, text, event})` for every step; returns an unsubscribe. */
      on: (fn) => {
        listeners.add(fn);
        handle.listen(true);
        if (!timer) {
          timer = setInterval(() => {
            for (const ev of JSON.parse(handle.take_events())) for (const f of listeners) f(ev);
          }, 50);
        }
        return () => {
          listeners.delete(fn);
          if (listeners.size === 0) { clearInterval(timer); timer = null; handle.listen(false); }
        };
      },
      destroy: () => {
        if (timer) clearInterval(timer);
        handle.destroy();
        canvas.remove();
      },
    };
    el.refinery = widget;
    return widget;
  }

  /** The engine alone: refines a .poly text, returns typed arrays and statistics (the
   *  engine-only module: a page that only meshes never loads the app). */
  async function refine(polyText, params = {}) {
    const m = await engineOnly();
    return m.refine_poly(String(polyText), JSON.stringify(params));
  }

  /** Waits until widget `w` has drawn its first frame and the page has shown it (two more
   *  animation frames), so the first widget of a page is interactive before the next one
   *  starts: every widget has its own WebGL context and egui, and started together the first
   *  could only show after all of them had drawn (0.3-0.5 s on a course page of seven). A
   *  widget that is not laid out (no size) or draws no frame within 60 animation frames does
   *  not hold up the others. */
  async function shown(el, w) {
    // In a background tab animation frames wait until the tab is shown: 100 ms at most.
    const raf = () => new Promise((r) => {
      requestAnimationFrame(r);
      setTimeout(r, 100);
    });
    if (!el.getClientRects().length) return;
    for (let k = 0; k < 60 && !(w.state().frames > 0); k++) await raf();
    await raf();
    await raf();
  }

  // Elements being mounted by a `mountAll` (a `scan()` meanwhile leaves them to it).
  const pending = new WeakSet();
  async function mountAll() {
    const els = Array.from(document.querySelectorAll("div[data-refinery]"))
      .filter((el) => !el.refinery && !pending.has(el));
    els.forEach((el) => pending.add(el));
    const widgets = [];
    for (const el of els) {
      if (el.refinery) continue;
      try {
        const o = await readOptions(el);
        const w = await mount(el, o);
        widgets.push(w);
        await shown(el, w);
      } catch (e) {
        if (!el.querySelector(".refinery-error")) showError(el, String(e && e.message ? e.message : e));
      } finally {
        pending.delete(el);
      }
    }
    return widgets;
  }

  // A page with widgets starts loading the engine at once (before DOMContentLoaded).
  // (A failed load is shown in each widget when it mounts, which tries again.)
  if (document.querySelector("div[data-refinery]")) engine().catch(() => {});
  const ready = new Promise((resolve) => {
    const go = () => mountAll().then(resolve);
    if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", go);
    else go();
  });
  /** Mounts the `div[data-refinery]` elements added since (e.g. by a page's script). */
  const scan = () => mountAll();
  /** Bytes of wasm memory the page's widgets hold (0 before the first loads); with "engine",
   *  the memory of `refine`'s module instead. */
  const memoryBytes = (which) => {
    const w = (which === "engine" ? engineOnly : engine).exports;
    return w && w.memory ? w.memory.buffer.byteLength : 0;
  };
  window.Refinery = { ready, mount, refine, scan, memoryBytes };
})();
