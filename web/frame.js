// The iframe form of a widget (web/embed.html#...): one widget filling the frame, its options
// from the URL's fragment (the names of the data-* attributes), and a postMessage protocol
// with the host page, so that a learning platform's wrapper (LTI, SCORM) can follow the
// steps and pass an exercise's score on:
//
//   to the host:   {source: "refinery", type: "ready", state}
//                  {source: "refinery", type: "height", height}        (CSS pixels)
//                  {source: "refinery", type: "step", step, kind, text}
//                  {source: "refinery", type: "exercise", asked, correct, max, step, kind, right}
//                  {source: "refinery", type: "state", state}          (answers {type: "state"})
//                  {source: "refinery", type: "error", message}
//   from the host: {source: "refinery", type: "command", step: 3}     (or back, seek, reset,
//                  run, cancel, play, options, answer: the widget API's words)
//                  {source: "refinery", type: "state"}
//
// A message that is not one of these is ignored (and answered with an "error" naming what
// was wrong); nothing is stored, no cookie is set, nothing is fetched from another origin.
(() => {
  "use strict";
  const host = window.parent !== window ? window.parent : null;
  const post = (msg) => {
    if (host) host.postMessage(Object.assign({ source: "refinery" }, msg), "*");
  };
  const el = document.getElementById("widget");

  // The fragment's options, as the attributes would give them.
  function options() {
    const o = {};
    const known = window.Refinery.OPTIONS;
    const q = new URLSearchParams(location.hash.replace(/^#/, ""));
    for (const [k, v] of q) {
      if (!known.includes(k)) throw new Error(`unknown parameter "${k}" (one of ${known.join(", ")})`);
      o[k] = v;
    }
    return o;
  }

  // Without a height of its own the widget fills the frame, and follows it when it resizes.
  function fill(opts) {
    if (opts.height !== undefined) return false;
    opts.height = String(Math.max(100, Math.min(4000, window.innerHeight)));
    return true;
  }
  // What the frame shows besides the canvas (a lesson's captions, an error), margins and all.
  const extra = () => {
    const stage = el.querySelector(".refinery-stage");
    return Math.max(0, el.getBoundingClientRect().height - (stage ? stage.getBoundingClientRect().height : 0));
  };
  const fit = (w) => w.setHeight(Math.max(100, Math.min(4000, Math.floor(window.innerHeight - extra()))));

  // The height of what the frame shows (the widget's element: not the frame's own viewport,
  // which a host that follows these messages would only ever grow).
  let lastHeight = -1;
  function sendHeight() {
    const h = Math.ceil(el.getBoundingClientRect().height);
    if (h !== lastHeight) {
      lastHeight = h;
      post({ type: "height", height: h });
    }
  }

  // Commands in the widget API's words; anything else is refused and changes nothing.
  function command(w, d) {
    const keys = Object.keys(d).filter((k) => k !== "source" && k !== "type");
    if (keys.length !== 1) throw new Error(`a command has one of step, back, seek, reset, run, cancel, play, options, answer (got ${keys.join(", ") || "none"})`);
    const k = keys[0];
    const v = d[k];
    const count = (x) => Number.isInteger(x) && x >= 0 && x <= 10000000;
    switch (k) {
      case "step": case "back":
        if (!count(v)) throw new Error(`${k}: a whole number of steps`);
        return w[k](v);
      case "seek":
        if (!count(v)) throw new Error("seek: a whole step number");
        return w.seek(v);
      case "reset": case "run": case "cancel":
        if (v !== true) throw new Error(`${k}: true`);
        return w[k]();
      case "play":
        if (typeof v !== "boolean") throw new Error("play: true or false");
        return w.play(v);
      case "options":
        if (!v || typeof v !== "object" || Array.isArray(v)) throw new Error("options: an object");
        return w.setParams(v);
      case "answer":
        return w.answer(v);
      default:
        throw new Error(`unknown command "${k}"`);
    }
  }

  // Messages from the host, from the start (before the widget runs they are answered "not
  // ready").
  let widget = null;
  let summary = null;
  window.addEventListener("message", (e) => {
    if (e.source !== host) return;
    const d = e.data;
    if (!d || typeof d !== "object" || d.source !== "refinery") return; // not for us
    try {
      if (!widget) throw new Error("not ready yet (wait for the \"ready\" message)");
      if (d.type === "command") command(widget, d);
      else if (d.type === "state") post({ type: "state", state: summary() });
      else throw new Error(`unknown message type "${d.type}"`);
    } catch (err) {
      post({ type: "error", message: "ignored: " + err.message });
    }
  });

  async function main() {
    let opts;
    try {
      opts = options();
    } catch (e) {
      el.textContent = "Refinery: " + e.message;
      post({ type: "error", message: e.message });
      sendHeight();
      return;
    }
    const filling = fill(opts);
    let w;
    try {
      w = await window.Refinery.mount(el, opts);
    } catch (e) {
      post({ type: "error", message: String(e && e.message ? e.message : e) });
      sendHeight();
      return;
    }
    // Ready once it has drawn (its state is that of a frame).
    for (let k = 0; k < 240 && !(w.state().frames > 0); k++) {
      await new Promise((r) => { requestAnimationFrame(r); setTimeout(r, 100); });
    }
    summary = () => {
      const s = w.state();
      return { step: s.step, known_steps: s.known_steps, done: s.done, triangles: s.triangles,
        vertices: s.vertices, last_event: s.last_event || null, exercise: s.exercise || null,
        error: s.error || null };
    };
    // Steps: every step forward (the last of each batch the widget reports), and any
    // move back.
    let reported = w.state().step;
    w.on((ev) => { pending = ev; });
    let pending = null;
    let asked = 0;
    const tick = () => {
      const s = w.state();
      if (pending || s.step !== reported) {
        const ev = pending && pending.step === s.step ? pending : null;
        pending = null;
        if (s.step !== reported) {
          reported = s.step;
          post({ type: "step", step: s.step, kind: ev ? ev.kind : s.last_event_kind || null,
            text: ev ? ev.text : s.last_event || null });
        }
      }
      const x = s.exercise;
      if (x && x.asked !== asked) {
        asked = x.asked;
        post({ type: "exercise", asked: x.asked, correct: x.correct, max: x.max,
          step: x.last ? x.last.step : null, kind: x.last ? x.last.kind : null,
          right: x.last ? x.last.correct : null });
      }
      sendHeight();
    };
    setInterval(tick, 100);
    if (filling) {
      fit(w); // the captions under it, now that they are there
      window.addEventListener("resize", () => fit(w));
    }
    new ResizeObserver(sendHeight).observe(el);
    widget = w;
    post({ type: "ready", state: summary() });
    sendHeight();
  }
  if (window.Refinery) window.Refinery.ready.then(main);
})();
