// Refinery widgets for course pages. One script tag:
//
//   <script src="web/embed.js" defer></script>
//   <div data-refinery data-example="segments-at-5" data-angle="25" data-mode="lesson"></div>
//
// turns every <div data-refinery ...> into an independent live widget, and exposes
// window.Refinery = { ready, mount(element, options), refine(polyText, params), scan(),
// memoryBytes(which), census() }. Any number of widgets per page: at most LIVE_CAP run at
// once (each holds a WebGL context); the others wait or are parked (below).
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
    "local-shells", "presplit", "wide-apices", "coarsen", "no-steiner", "convex-hull", "budget", "size", "size-floor", "holes",
    "step", "autoplay", "speed", "mode", "exercise", "questions", "panels", "editable", "height",
    "gpu", "shading", "overlays", "lesson-json", "lesson-src"];
  // A lesson of one's own (data-lesson-json, or data-lesson-src: a .json on this site): steps
  // with captions, played under the canvas (below). At most this many steps and characters.
  const MAX_LESSON_STEPS = 500;
  const MAX_CAPTION = 4000;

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
            load.module = m;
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
    load.module = null; // ...and its bindings
    return load;
  }
  // The app (every widget).
  const engine = loader("pkg", "refinery_app");
  // The engine alone (`Refinery.refine`): its own module, about a sixth of the app's (with the drawing readers),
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
    if (o["lesson-src"] !== undefined) {
      const url = new URL(o["lesson-src"], location.href);
      if (url.origin !== location.origin) throw new Error(`data-lesson-src must be on this site (${url.origin})`);
      const r = await fetch(url, { credentials: "same-origin" });
      if (!r.ok) throw new Error(`data-lesson-src: ${url.pathname}: HTTP ${r.status}`);
      const text = await r.text();
      if (text.length > MAX_POLY) throw new Error("data-lesson-src: the file is too large");
      o["lesson-json"] = text;
      delete o["lesson-src"];
    }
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

  /** A lesson of one's own, checked (it comes from a page nobody vetted): `{title?,
   *  options?, steps: [{step, caption, highlight?}]}`. Returns the lesson and the options
   *  with the lesson's own under the element's. Errors name the culprit. */
  function parseLesson(text, attrs) {
    let l;
    try {
      l = typeof text === "string" ? JSON.parse(text) : text;
    } catch (e) {
      throw new Error(`lesson-json: not JSON (${e.message})`);
    }
    if (!l || typeof l !== "object" || Array.isArray(l)) throw new Error("lesson-json: an object {title, options, steps}");
    for (const k of Object.keys(l)) {
      if (!["title", "options", "steps", "refinery_lesson"].includes(k)) {
        throw new Error(`lesson-json: unknown key "${k}" (title, options, steps)`);
      }
    }
    if (l.title !== undefined && (typeof l.title !== "string" || l.title.length > 200)) {
      throw new Error("lesson-json: title: text of at most 200 characters");
    }
    const opts = {};
    if (l.options !== undefined) {
      if (!l.options || typeof l.options !== "object" || Array.isArray(l.options)) throw new Error("lesson-json: options: an object");
      for (const [k, v] of Object.entries(l.options)) {
        if (!OPTIONS.includes(k) || k.startsWith("lesson-")) throw new Error(`lesson-json: options: unknown option "${k}"`);
        if (!["string", "number", "boolean"].includes(typeof v)) throw new Error(`lesson-json: options.${k}: a string or a number`);
        opts[k] = String(v);
      }
    }
    if (!Array.isArray(l.steps) || l.steps.length === 0) throw new Error("lesson-json: steps: a list of {step, caption}");
    if (l.steps.length > MAX_LESSON_STEPS) throw new Error(`lesson-json: steps: at most ${MAX_LESSON_STEPS}`);
    const steps = l.steps.map((st, i) => {
      const at = `lesson-json: steps[${i}]`;
      if (!st || typeof st !== "object") throw new Error(`${at}: an object {step, caption}`);
      for (const k of Object.keys(st)) {
        if (!["step", "caption", "highlight"].includes(k)) throw new Error(`${at}: unknown key "${k}" (step, caption, highlight)`);
      }
      if (!Number.isInteger(st.step) || st.step < 0 || st.step > 10000000) throw new Error(`${at}.step: a whole step number`);
      if (typeof st.caption !== "string" || st.caption.length > MAX_CAPTION) throw new Error(`${at}.caption: text of at most ${MAX_CAPTION} characters`);
      let h = null;
      if (st.highlight !== undefined && st.highlight !== null) {
        if (typeof st.highlight !== "object" || Array.isArray(st.highlight)) throw new Error(`${at}.highlight: an object {overlays, shading}`);
        h = {};
        for (const [k, v] of Object.entries(st.highlight)) {
          if (k === "overlays" && (typeof v === "string" || (Array.isArray(v) && v.every((x) => typeof x === "string")))) h.overlays = v;
          else if (k === "shading" && typeof v === "string") h.shading = v;
          else throw new Error(`${at}.highlight.${k}: overlays (names) or shading (a name)`);
        }
      }
      return { step: st.step, caption: st.caption, highlight: h };
    });
    steps.sort((a, b) => a.step - b.step);
    const merged = Object.assign(opts, attrs);
    delete merged["lesson-json"];
    return { lesson: { title: l.title || "", steps }, opts: merged };
  }

  // The lesson's captions under the canvas: the caption of the last lesson step at or
  // before the widget's step, Previous / Next to move between them, and the highlight of
  // each. Captions are plain text ($...$ left as typed): a `refinery-caption` event on the
  // element tells the page's maths renderer to typeset it.
  function lessonBar(s) {
    const l = s.lesson;
    const bar = document.createElement("div");
    bar.className = "refinery-lesson";
    bar.style.cssText = "display:flex;gap:.6em;align-items:flex-start;padding:.5em .7em;" +
      "border-top:1px solid #dde;background:#f7f8fb;font:15px/1.45 system-ui,sans-serif;color:#223";
    const nav = document.createElement("div");
    nav.style.cssText = "display:flex;gap:.3em;align-items:center;flex:none";
    const button = (label, title) => {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = label;
      b.title = title;
      b.style.cssText = "font:inherit;min-width:2.4em;min-height:2.2em;cursor:pointer";
      nav.appendChild(b);
      return b;
    };
    const prev = button("‹", "The lesson's previous step");
    const count = document.createElement("span");
    count.style.cssText = "min-width:3.5em;text-align:center;font-variant-numeric:tabular-nums";
    nav.appendChild(count);
    const next = button("›", "The lesson's next step");
    const text = document.createElement("div");
    text.className = "refinery-caption";
    text.setAttribute("aria-live", "polite");
    text.style.cssText = "flex:1;white-space:pre-wrap";
    if (l.title) {
      const t = document.createElement("strong");
      t.className = "refinery-lesson-title";
      t.textContent = l.title;
      t.style.display = "block";
      const box = document.createElement("div");
      box.style.flex = "1";
      box.append(t, text);
      bar.append(nav, box);
    } else {
      bar.append(nav, text);
    }
    s.el.appendChild(bar);
    const index = (step) => {
      let k = 0;
      for (let i = 0; i < l.steps.length; i++) if (l.steps[i].step <= step) k = i;
      return k;
    };
    const anyHighlight = l.steps.some((st) => st.highlight);
    let shown = -1;
    const show = (k) => {
      s.lessonIndex = k;
      if (k === shown) return;
      shown = k;
      const st = l.steps[k];
      text.textContent = st.caption;
      count.textContent = `${k + 1} / ${l.steps.length}`;
      prev.disabled = k === 0;
      next.disabled = k === l.steps.length - 1;
      if (anyHighlight) {
        try {
          s.widget.viewCommand(st.highlight || { overlays: "none", shading: "plain" });
        } catch (e) {
          showError(s.el, `lesson-json: steps[${k}].highlight: ${message(e)}`);
        }
      }
      s.el.dispatchEvent(new CustomEvent("refinery-caption", { bubbles: true,
        detail: { index: k, step: st.step, caption: st.caption } }));
    };
    prev.addEventListener("click", () => s.widget.seek(l.steps[Math.max(0, s.lessonIndex - 1)].step));
    next.addEventListener("click", () => s.widget.seek(l.steps[Math.min(l.steps.length - 1, s.lessonIndex + 1)].step));
    // The caption follows the widget's step (its own buttons and keys move it too).
    s.lessonTick = () => {
      if (s.phase !== "live") return;
      show(index(JSON.parse(s.handle.state()).step));
    };
    s.lessonTimer = setInterval(s.lessonTick, 100);
    s.lessonBar = bar;
    show(index(s.opts.step !== undefined ? Number(s.opts.step) : l.steps[0].step));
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
   *  or the focus leaves it. Until then a swipe over it scrolls the page. The element's
   *  listeners are added once; each canvas the widget starts on (it may be parked and come
   *  back) gets its own. */
  function engagement(s) {
    const el = s.el;
    s.engaged = false;
    s.setEngaged = (on) => {
      if (on) touch(s);
      if (on === s.engaged && s.engagedSent === s.handle) return;
      s.engaged = on;
      s.engagedSent = s.handle;
      if (s.handle) s.handle.set_engaged(on);
      if (s.canvas) s.canvas.style.touchAction = on ? "none" : "auto";
      el.toggleAttribute("data-engaged", on);
    };
    // Tab leaves the widget (egui would keep it for its own focus order and trap the
    // keyboard in the page): the key never reaches eframe, the browser moves the focus.
    const tab = (e) => {
      if (e.key === "Tab" && !e.ctrlKey && !e.metaKey && !e.altKey) e.stopPropagation();
    };
    const away = (e) => { if (!el.contains(e.target)) s.setEngaged(false); };
    const left = (e) => {
      // Not when another widget's start takes the focus a moment (it comes back).
      if (isStartingInput(e.relatedTarget)) return;
      if (!e.relatedTarget || !el.contains(e.relatedTarget)) s.setEngaged(false);
    };
    el.addEventListener("keydown", tab, true);
    document.addEventListener("pointerdown", away, true);
    el.addEventListener("focusout", left);
    // Taken off when the widget is destroyed (the element may be mounted again).
    s.unlisten = () => {
      el.removeEventListener("keydown", tab, true);
      document.removeEventListener("pointerdown", away, true);
      el.removeEventListener("focusout", left);
    };
  }
  function engageCanvas(s, canvas) {
    let down = null;
    canvas.addEventListener("pointerdown", (e) => { down = { x: e.clientX, y: e.clientY }; }, true);
    canvas.addEventListener("pointercancel", () => { down = null; }, true); // the page scrolled
    canvas.addEventListener("pointerup", (e) => {
      if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 12) s.setEngaged(true);
      down = null;
    }, true);
    canvas.addEventListener("keydown", () => s.setEngaged(true), true);
    s.engagedSent = null;
    s.setEngaged(false);
  }

  // ---------------------------------------------------------------------------------------
  // Any number of widgets on a page (#31). Every widget holds a WebGL context while it runs,
  // and the browser keeps about 16 per page (Chromium loses the oldest beyond). So at most
  // LIVE_CAP widgets run at once: a widget starts as it approaches the viewport, and one far
  // off screen is *parked* — its last frame kept as a still picture, where it was kept as a
  // record (document, step, view, play, exercise score: `park_state`), its runner destroyed
  // and its context given back — and comes back from that record when the reader returns
  // (or when the page's script calls it). A page of up to LIVE_CAP widgets starts them all,
  // the nearest first, and never parks one for its distance.
  const LIVE_CAP = 8;
  const NEAR = "50% 0px";   // a widget this close to the viewport starts
  const KEEP = "150% 0px";  // ...one this close too, while 3 of the 8 are free; one farther
                            // than this is parked (on a long page)
  const slots = [];
  let liveCount = 0;

  const raf = () => new Promise((r) => {
    requestAnimationFrame(r);
    setTimeout(r, 100); // a background tab has no animation frames
  });
  const message = (e) => String(e && e.message ? e.message : e);

  // Where the widget is on screen: 0 in view, else how far (px) from the viewport.
  function distance(s) {
    const r = s.el.getBoundingClientRect();
    const h = window.innerHeight || document.documentElement.clientHeight;
    if (r.bottom < 0) return -r.bottom;
    if (r.top > h) return r.top - h;
    return 0;
  }

  let nearObserver = null;
  let keepObserver = null;
  function observe(s) {
    if (!("IntersectionObserver" in window)) { s.near = true; s.kept = true; return; }
    if (!nearObserver) {
      nearObserver = new IntersectionObserver((entries) => {
        for (const e of entries) {
          const t = e.target.__refinerySlot;
          if (t) {
            t.near = e.isIntersecting;
            if (t.near) {
              touch(t);
              t.seen = true;
              if (t.phase === "lost" && t.losses <= 3) t.want = true;
            }
          }
        }
        pump();
      }, { rootMargin: NEAR });
      keepObserver = new IntersectionObserver((entries) => {
        for (const e of entries) {
          const t = e.target.__refinerySlot;
          if (t) {
            t.kept = e.isIntersecting;
            // The reader has scrolled to a widget the script woke, and away: it may go.
            if (!t.kept && t.seen) t.pinned = false;
          }
        }
        pump();
      }, { rootMargin: KEEP });
    }
    s.el.__refinerySlot = s;
    // Known at once (the observers report later, and then again on every change).
    const h = window.innerHeight || 800;
    const d = distance(s);
    s.near = d <= 0.5 * h;
    s.kept = d <= 1.5 * h;
    nearObserver.observe(s.el);
    keepObserver.observe(s.el);
  }

  // What the widget shows where its canvas is: a stage of its height, holding the canvas
  // while it runs and its still picture (with a note) while it is parked or starting.
  function stage(s) {
    if (!s.stage) {
      s.stage = document.createElement("div");
      s.stage.className = "refinery-stage";
      // A light box until the widget draws (a widget waiting off screen shows it too).
      s.stage.style.cssText = `position:relative;height:${s.height}px;background:#f3f4f8`;
      s.el.appendChild(s.stage);
    }
    return s.stage;
  }
  function setNote(s, text) {
    let n = s.note;
    if (!text) { if (n) { n.remove(); s.note = null; } return; }
    if (!n) {
      n = s.note = document.createElement("div");
      n.className = "refinery-note";
      n.setAttribute("role", "status");
      n.style.cssText = "position:absolute;left:8px;bottom:8px;max-width:calc(100% - 16px);" +
        "padding:.3em .6em;border-radius:4px;background:rgba(255,255,255,.92);color:#223;" +
        "font:13px system-ui,sans-serif;box-shadow:0 0 0 1px #ccd;cursor:pointer";
      n.addEventListener("click", () => wake(s, true));
      stage(s).appendChild(n);
    }
    n.textContent = text;
  }
  // The frame read back (RGBA, bottom row first) as the widget's still picture.
  function showPicture(s, pic) {
    const c = document.createElement("canvas");
    c.width = pic.width;
    c.height = pic.height;
    const img = new ImageData(pic.width, pic.height);
    const row = pic.width * 4;
    for (let y = 0; y < pic.height; y++) {
      img.data.set(pic.data.subarray((pic.height - 1 - y) * row, (pic.height - y) * row), y * row);
    }
    for (let i = 3; i < img.data.length; i += 4) img.data[i] = 255;
    c.getContext("2d").putImageData(img, 0, 0);
    c.className = "refinery-picture";
    c.setAttribute("aria-hidden", "true");
    c.style.cssText = "position:absolute;left:0;top:0;width:100%;height:100%;display:block";
    c.addEventListener("click", () => wake(s, true));
    dropPicture(s);
    s.picture = c;
    stage(s).insertBefore(c, s.note || null);
    // Kept as a PNG (a few KB for a figure) rather than a canvas's backing store.
    if (c.toBlob) {
      c.toBlob((blob) => {
        if (!blob || s.picture !== c) return;
        const i = document.createElement("img");
        i.className = c.className;
        i.alt = "";
        i.setAttribute("aria-hidden", "true");
        i.style.cssText = c.style.cssText;
        i.addEventListener("click", () => wake(s, true));
        const url = URL.createObjectURL(blob);
        i.onload = () => {
          if (s.picture !== c) { URL.revokeObjectURL(url); return; }
          c.replaceWith(i);
          c.width = c.height = 0;
          s.picture = i;
          s.pictureUrl = url;
        };
        i.src = url;
      }, "image/png");
    }
  }
  function dropPicture(s) {
    if (s.picture) s.picture.remove();
    if (s.pictureUrl) URL.revokeObjectURL(s.pictureUrl);
    s.picture = null;
    s.pictureUrl = null;
  }

  // The runner, its context and its DOM go; the slot keeps the record and the picture.
  function stop(s) {
    const h = s.handle;
    const canvas = s.canvas;
    s.handle = null;
    s.canvas = null;
    if (s.timer) { clearInterval(s.timer); s.timer = null; }
    if (h) {
      try { h.destroy(); } catch (e) { /* already gone */ }
      // Its memory back to the page's wasm heap (not while its start is still running).
      if (s.phase !== "starting") { try { h.free(); } catch (e) { /* freed */ } }
      liveCount--;
    }
    if (canvas) {
      // Given back at once, not when the canvas is collected (the browser counts it till then).
      try {
        const gl = canvas.getContext("webgl2") || canvas.getContext("webgl");
        const ext = gl && !gl.isContextLost() && gl.getExtension("WEBGL_lose_context");
        if (ext) { s.releasing = true; ext.loseContext(); }
      } catch (e) { /* no context */ }
      s.releasing = false;
      canvas.remove();
    }
    if (s.stage) for (const n of s.stage.querySelectorAll(".refinery-live, input")) n.remove();
  }

  // Parks a live widget: its picture (one frame read back, at most a few frames' wait), its
  // record, then the runner stopped.
  async function park(s, why) {
    if (s.phase !== "live") return;
    s.phase = "parking";
    const h = s.handle;
    let pic;
    try {
      h.request_picture();
      for (let k = 0; k < 20 && !(pic = h.take_picture()); k++) await raf();
    } catch (e) { pic = undefined; }
    if (s.phase !== "parking" || s.handle !== h) return; // lost meanwhile
    remember(s);
    if (pic) showPicture(s, pic);
    stop(s);
    s.phase = "parked";
    s.parks++;
    s.why = why;
    setNote(s, "Paused off screen: it resumes when you scroll to it (or click here).");
    setTimeout(pump, 0); // a command that came meanwhile, or a widget waiting for room
  }
  function remember(s) {
    try {
      const o = JSON.parse(s.handle.state());
      o.frames += s.frameBase;
      s.last = o;
    } catch (e) { /* keeps the one before */ }
    try { s.resume = s.handle.park_state(); } catch (e) { /* not running: the one before */ }
  }

  // The context was lost (the browser's limit, a GPU reset, a phone putting the tab away):
  // said in state(), shown on the widget, and the widget starts again on a new canvas when
  // it is in view (or clicked).
  function lost(s, canvas) {
    if (s.releasing || s.canvas !== canvas) return;
    s.losses++;
    s.lossesTotal++;
    if (s.phase === "live" || s.phase === "parking") remember(s);
    stop(s);
    s.phase = "lost";
    setNote(s, "This figure lost its graphics context (the browser took it back). " +
      "It draws again when it is in view — or click here.");
    // In view: again at once, unless it keeps being lost (then on a click).
    s.want = s.losses <= 3 && (s.near || distance(s) === 0);
    setTimeout(pump, 0);
  }

  // Starts (or restarts) a widget's runner on a new canvas.
  async function start(s) {
    s.phase = "starting";
    const canvas = document.createElement("canvas");
    canvas.className = "refinery-canvas";
    canvas.style.cssText = `display:block;width:100%;height:${s.height}px`;
    canvas.tabIndex = 0;
    stage(s).insertBefore(canvas, stage(s).firstChild);
    canvas.addEventListener("webglcontextlost", (e) => { e.preventDefault(); lost(s, canvas); });
    let handle = null;
    const t0 = performance.now();
    try {
      const m = await engine();
      if (s.phase !== "starting") { canvas.remove(); return; } // destroyed meanwhile
      handle = new m.WebHandle();
      if (s.resume) handle.set_resume(s.resume);
      // Frames count on across restarts (state().frames only rises).
      s.frameBase = s.last ? s.last.frames : 0;
      s.handle = handle;
      s.canvas = canvas;
      liveCount++;
      engageCanvas(s, canvas);
      startingFocus(s.el, true);
      try {
        await handle.start_with(canvas, JSON.stringify(s.opts));
      } finally {
        startingFocus(s.el, false);
      }
      // eframe's hidden text input (for typing into egui) is no Tab stop of its own: Tab
      // reaches the canvas, and eframe moves the focus to the input when text is edited.
      for (const i of s.el.querySelectorAll("input")) i.tabIndex = -1;
    } catch (e) {
      if (s.handle === handle) stop(s);
      else canvas.remove();
      if (handle) { try { handle.free(); } catch (f) { /* freed */ } }
      if (s.phase === "destroyed") return;
      s.phase = "error";
      s.error = message(e);
      dropPicture(s);
      setNote(s, null);
      showError(s.el, s.error);
      for (const k of s.wakers.splice(0)) k.reject(e);
      throw e;
    }
    if (s.handle !== handle) return; // lost while starting
    s.phase = "live";
    s.want = false;
    touch(s);
    if (s.startedMs === null) s.startedMs = performance.now() - t0;
    s.starts++;
    if (s.listeners.size) listen(s);
    for (const k of s.wakers.splice(0)) k.resolve(s.widget);
    // The picture stays over the canvas until the canvas has drawn (no blank between); a
    // widget that has drawn again is no longer counted as lost.
    const drew = () => s.phase === "live" && s.handle === handle && JSON.parse(handle.state()).frames > 0;
    const whenDrawn = async () => {
      await shown(s.el, s);
      while (s.phase === "live" && s.handle === handle && !drew()) await new Promise((r) => setTimeout(r, 250));
      if (!drew()) return;
      dropPicture(s);
      setNote(s, null);
      s.losses = 0;
    };
    if (s.picture || s.note || s.losses) whenDrawn();
    // Commands that came while it was parked, in order.
    const pending = s.pending.splice(0);
    for (const c of pending) {
      try { handle.command(c); } catch (e) { /* reported by the call that queued it */ }
    }
    if (s.last && s.last.running && !pending.length) handle.command(JSON.stringify({ run: true }));
    if (s.view) {
      try { handle.command(JSON.stringify({ view: s.view })); } catch (e) { showError(s.el, `lesson-json: highlight: ${message(e)}`); }
      s.view = null;
    }
  }

  // Asks for a widget to be live (a command from the page's script, a click on its picture).
  function wake(s, now) {
    if (s.phase === "live" || s.phase === "error") return;
    s.want = true;
    if (now) s.losses = 0;
    pump();
  }

  // One widget starts at a time, the most wanted first (asked for by the script or the
  // reader, then in view, then near), each once the one before has drawn and been shown.
  let pumping = false;
  async function pump() {
    if (pumping) return;
    pumping = true;
    try {
      for (;;) {
        const many = slots.length > LIVE_CAP;
        // On a long page, the widgets far off screen are parked.
        const parks = [];
        if (many) {
          for (const s of slots) {
            if (s.phase === "live" && s.scanned && !s.kept && !s.want && !s.pinned) {
              parks.push(park(s, "far"));
            }
          }
        }
        await Promise.all(parks);
        // Those near the view; on a long page, while there is room to spare, also those a
        // little farther (within KEEP), so that the next figure is ready as the reader gets
        // there (the page opens on its title: its first figures start at once).
        const spare = liveCount < LIVE_CAP - 2;
        const candidates = slots.filter((s) =>
          ["waiting", "parked", "lost"].includes(s.phase) &&
          (s.want || (s.phase !== "lost" && (s.near || !many || (spare && s.kept)))));
        if (!candidates.length) break;
        const rank = (s) => (s.want ? 0 : 1e9) + distance(s);
        candidates.sort((a, b) => rank(a) - rank(b));
        const next = candidates[0];
        if (liveCount >= LIVE_CAP) {
          const room = makeRoom(next);
          if (!room) break;
          await room;
          // Destroyed or started meanwhile: choose again.
          if (!slots.includes(next) || !["waiting", "parked", "lost"].includes(next.phase)) continue;
        }
        next.want = false;
        try {
          await start(next);
          await shown(next.el, next);
        } catch (e) { /* shown in that widget */ }
      }
    } finally {
      pumping = false;
    }
    for (const f of settledWaiters.splice(0)) f();
  }
  // Parks the live widget that matters least to make room for `next` (the promise of
  // that): one out of view rather than in it, not engaged, the one used longest ago (a
  // reader's scroll leaves the widgets passed long ago; a script's, those it has not called).
  // Null if none may go: for a widget coming into view only ones out of view do; for one a
  // script or the reader asked for, any.
  function makeRoom(next) {
    const cost = (s) => (s.near ? 2e15 : 0) + (s.engaged ? 1e15 : 0) + s.used;
    const live = slots.filter((s) => s.phase === "live" && s !== next);
    live.sort((a, b) => cost(a) - cost(b));
    const victim = live[0];
    // Only a widget in view (or near) may push out one in view; one the script calls far off
    // waits, its commands queued, until one out of view can go.
    if (!victim || ((!next.want || !next.near) && (victim.near || victim.engaged))) return null;
    return park(victim, "room");
  }
  // A widget the page's script calls stays live (not parked for its distance) until the
  // reader has scrolled to it and away again; it may still be parked to make room.
  function pin(s) {
    s.pinned = true;
    s.seen = s.near;
  }
  let clock = 0;
  const touch = (s) => { s.used = ++clock; };
  const settledWaiters = [];

  function listen(s) {
    s.handle.listen(true);
    if (!s.timer) {
      s.timer = setInterval(() => {
        if (!s.handle) return;
        for (const ev of JSON.parse(s.handle.take_events())) for (const f of s.listeners) f(ev);
      }, 50);
    }
  }

  // The widget object (`element.refinery`): the same calls whether it is live or parked; a
  // call that needs it running wakes it and is applied once it runs.
  function widgetOf(s) {
    const send = (c) => {
      touch(s);
      pin(s);
      const json = JSON.stringify(c);
      if (s.phase === "live") return s.handle.command(json);
      if (s.phase === "error") throw new Error(s.error);
      if (engine.module) engine.module.check_command(json); // an error now, not when it runs
      s.pending.push(json);
      wake(s);
    };
    const w = {
      element: s.el,
      get startedMs() { return s.startedMs; },
      /** The app's state (see README); `live`, `lifecycle` (`waiting`, `starting`, `live`,
       *  `parking`, `parked`, `lost`, `error`), `context` (`ok`, `lost`, `released`) and the
       *  counts `parks`, `starts`, `context_losses` (since it last drew) and `contexts_lost`
       *  (all since the page loaded) say where the widget is. */
      state: () => {
        let o;
        if (s.phase === "live") {
          o = JSON.parse(s.handle.state());
          // Until its first frame a restarted widget says where it was, not a blank state.
          if (!o.started && s.last) o = Object.assign({}, s.last);
          else o.frames += s.frameBase;
        } else o = Object.assign({}, s.last || { started: false, frames: 0, step: s.opts.step ? Number(s.opts.step) : 0 });
        if (s.phase !== "live" && s.pending.length) o.pending_commands = s.pending.length;
        o.live = s.phase === "live";
        o.lifecycle = s.phase;
        o.context = s.phase === "live" ? "ok" : s.phase === "lost" ? "lost" : "released";
        o.parks = s.parks;
        o.starts = s.starts;
        o.context_losses = s.losses;
        o.contexts_lost = s.lossesTotal;
        if (s.lesson) {
          // The caption of the step the widget is at now (the bar's timer may not have run
          // since the last command).
          if (s.lessonTick) s.lessonTick();
          const st = s.lesson.steps[s.lessonIndex];
          o.lesson_step = { index: s.lessonIndex, of: s.lesson.steps.length, step: st.step,
            caption: st.caption };
        }
        return o;
      },
      step: (n = 1) => send({ step: n }),
      back: (n = 1) => send({ back: n }),
      seek: (n) => send({ seek: n }),
      run: () => send({ run: true }),
      cancel: () => send({ cancel: true }),
      reset: () => send({ reset: true }),
      play: (on = true) => send({ play: !!on }),
      /** Replaces the drawing by a `.poly` text or a drawing; `format` (`poly`, `node`, `svg`,
       *  `dxf`, `geojson`) names it, else its first characters do. */
      setPslg: (text, format) => send(format === undefined ? { poly: String(text) } : { poly: String(text), format: String(format) }),
      setParams: (o) => send({ options: o }),
      /** What the canvas shows besides the mesh: `{overlays: "radii,parents", shading:
       *  "quality"}` (a lesson step's highlight). */
      viewCommand: (v) => {
        if (s.phase === "live") return s.handle.command(JSON.stringify({ view: v }));
        s.view = v; // applied when it runs (a highlight wakes nothing)
      },
      /** Exercise mode: answers the question waiting with `{x, y}`, `{segment: [a, b]}`
       *  (vertex ids), `"accept"` or `"reject"`; the result is in `state().exercise.last`. */
      answer: (value) => send({ answer: value }),
      /** A self-contained animated SVG of steps `fromStep`..`toStep` (no script; one group
       *  `data-step` per frame, drawing only what changed). Needs the widget live
       *  (`await w.wake()` first if it is parked). */
      animationSvg: (fromStep, toStep) => {
        if (s.phase === "live") return s.handle.animation_svg(Number(fromStep), Number(toStep));
        if (s.phase === "error") throw new Error(s.error);
        // Parked or not started: refined here from its record (or its options).
        if (!engine.module) throw new Error("the engine is still loading: await Refinery.ready first");
        return engine.module.animation_svg_of(JSON.stringify(s.opts), s.resume || undefined,
          Number(fromStep), Number(toStep));
      },
      /** Calls `fn({step, kind, text, event})` for every step; returns an unsubscribe. */
      on: (fn) => {
        s.listeners.add(fn);
        if (s.phase === "live") listen(s);
        return () => {
          s.listeners.delete(fn);
          if (s.listeners.size === 0 && s.timer) {
            clearInterval(s.timer);
            s.timer = null;
            if (s.handle) s.handle.listen(false);
          }
        };
      },
      /** Sets the canvas's height in CSS pixels (100-4000), e.g. to follow an iframe. */
      setHeight: (px) => {
        const h = Number(px);
        if (!(h >= 100 && h <= 4000)) throw new Error(`height ${px}: must be between 100 and 4000`);
        s.height = h;
        if (s.stage) s.stage.style.height = `${h}px`;
        if (s.canvas) s.canvas.style.height = `${h}px`;
      },
      /** Parks the widget now (its picture kept; it comes back when in view or woken). */
      park: () => park(s, "asked"),
      /** Makes the widget live (parking another if LIVE_CAP are); resolves once it runs. */
      wake: () => new Promise((resolve, reject) => {
        if (s.phase === "live") return resolve(w);
        if (s.phase === "error") return reject(new Error(s.error));
        s.wakers.push({ resolve, reject });
        pin(s);
        wake(s, true);
      }),
      destroy: () => {
        stop(s);
        s.phase = "destroyed";
        dropPicture(s);
        setNote(s, null);
        if (s.unlisten) s.unlisten();
        if (s.lessonTimer) clearInterval(s.lessonTimer);
        if (s.lessonBar) s.lessonBar.remove();
        for (const k of s.wakers.splice(0)) k.reject(new Error("the widget was destroyed"));
        if (nearObserver) { nearObserver.unobserve(s.el); keepObserver.unobserve(s.el); }
        const i = slots.indexOf(s);
        if (i >= 0) slots.splice(i, 1);
        if (s.stage) s.stage.remove();
        delete s.el.refinery;
        pump();
      },
    };
    return w;
  }

  function slotFor(el, opts, scanned) {
    // Mounted again on the same element: the widget that was there goes first.
    const old = el.__refinerySlot;
    if (old && old.phase !== "destroyed" && old.widget) old.widget.destroy();
    let lesson = null;
    if (opts["lesson-json"] !== undefined) {
      try {
        ({ lesson, opts } = parseLesson(opts["lesson-json"], opts));
      } catch (e) {
        showError(el, message(e));
        throw e;
      }
      // The lesson starts at its first step (unless the element names one).
      if (opts.step === undefined && lesson.steps[0].step > 0) opts.step = String(lesson.steps[0].step);
      if (opts.mode === undefined) opts.mode = "lesson";
    }
    let height = 480;
    if (opts.height !== undefined) {
      height = Number(String(opts.height).replace(/px$/, ""));
      if (!(height >= 100 && height <= 4000)) {
        showError(el, `height="${opts.height}": must be between 100 and 4000`);
        throw new Error("bad height");
      }
    }
    // Checked now, once the engine is loaded (a bad option is shown at once, not when the
    // reader gets there; `mount` reports it when it starts).
    if (engine.module) {
      try {
        engine.module.check_options(JSON.stringify(opts));
      } catch (e) {
        showError(el, message(e));
        throw e;
      }
    }
    el.classList.add("refinery-widget");
    focusStyle();
    const s = {
      lesson, lessonIndex: 0,
      el, opts, height, scanned, phase: "waiting", handle: null, canvas: null, stage: null,
      picture: null, pictureUrl: null, note: null, resume: null, last: null, near: false,
      kept: false, want: false, used: 0, frameBase: 0, pinned: false, seen: false, pending: [], listeners: new Set(), timer: null, losses: 0, lossesTotal: 0,
      parks: 0, starts: 0, error: null, startedMs: null, wakers: [], releasing: false,
    };
    engagement(s);
    stage(s);
    slots.push(s);
    const w = widgetOf(s);
    el.refinery = w;
    s.widget = w;
    if (lesson) lessonBar(s);
    observe(s);
    return s;
  }

  /** Mounts a widget into `el` with options (the data-* names, as strings or numbers): it
   *  starts at once (parking another if LIVE_CAP run); resolves once it runs. */
  async function mount(el, options) {
    const s = slotFor(el, Object.assign({}, options), false);
    s.near = true;
    await s.widget.wake();
    return s.widget;
  }

  /** Waits until widget `w` has drawn its first frame and the page has shown it (two more
   *  animation frames), so the first widget of a page is interactive before the next one
   *  starts: every widget has its own WebGL context and egui, and started together the first
   *  could only show after all of them had drawn (0.3-0.5 s on a course page of seven). A
   *  widget that is not laid out (no size) or draws no frame within 60 animation frames does
   *  not hold up the others. */
  async function shown(el, s) {
    if (!el.getClientRects().length) return;
    const frames = () => (s.phase === "live" && s.handle ? JSON.parse(s.handle.state()).frames : 0);
    for (let k = 0; k < 60 && s.phase === "live" && !(frames() > 0); k++) await raf();
    await raf();
    await raf();
  }

  /** The engine alone: refines a .poly text or a drawing (format: svg, dxf, geojson), returns
   *  typed arrays and statistics (the engine-only module: a page that only meshes never
   *  loads the app); `size` may be a function (x, y) => the edge length wanted there. */
  async function refine(polyText, params = {}) {
    const m = await engineOnly();
    // A size function (size: (x, y) => length) goes to the engine as a callback; a size
    // expression (a string) in the parameters.
    const { size, ...rest } = params || {};
    const fn = typeof size === "function" ? size : undefined;
    return m.refine_poly(String(polyText), JSON.stringify(fn ? rest : params || {}), fn);
  }

  // Elements being read by a `mountAll` (a `scan()` meanwhile leaves them to it).
  const pending = new WeakSet();
  async function mountAll() {
    const els = Array.from(document.querySelectorAll("div[data-refinery]"))
      .filter((el) => !el.refinery && !pending.has(el));
    els.forEach((el) => pending.add(el));
    const made = [];
    for (const el of els) {
      try {
        const o = await readOptions(el);
        await engine(); // (for the check of the options in slotFor)
        made.push(slotFor(el, o, true));
      } catch (e) {
        if (!el.querySelector(".refinery-error")) showError(el, message(e));
      } finally {
        pending.delete(el);
      }
    }
    // The widgets that start now (those in view and near; all of them on a page of up to
    // LIVE_CAP), the nearest first.
    await new Promise((r) => { settledWaiters.push(r); pump(); });
    return made.filter((s) => s.phase === "live").map((s) => s.widget);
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
  /** The page's widgets and where each is: `{live, parked, waiting, lost, cap, widgets:
   *  [{id, lifecycle, parks, starts, context_losses, contexts_lost}]}`; `contexts_lost` counts
   *  every context lost on the page since it loaded. */
  const census = () => {
    const c = { live: 0, parked: 0, waiting: 0, lost: 0, contexts_lost: 0, cap: LIVE_CAP, widgets: [] };
    for (const s of slots) {
      if (s.phase === "live") c.live++;
      else if (s.phase === "parked") c.parked++;
      else if (s.phase === "waiting") c.waiting++;
      else if (s.phase === "lost") c.lost++;
      c.contexts_lost += s.lossesTotal;
      c.widgets.push({ id: s.el.id || null, lifecycle: s.phase, parks: s.parks, starts: s.starts,
        context_losses: s.losses, contexts_lost: s.lossesTotal });
    }
    return c;
  };
  window.Refinery = { ready, mount, refine, scan, memoryBytes, census, LIVE_CAP, OPTIONS };
})();
