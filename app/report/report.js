// rtdenoise bench report: the image comparer and the live SVGF panel (onnxruntime-web). No network, works from file://.
(function () {
  "use strict";
  const R = window.REPORT;
  const $ = (id) => document.getElementById(id);
  const pad4 = (i) => String(i).padStart(4, "0");

  // ---- image comparer: two methods of one sequence and frame, split by a draggable line --------------------
  function initComparer() {
    const seqs = Object.keys(R.comparer);
    const seqSel = $("cmp-seq"), leftSel = $("cmp-left"), rightSel = $("cmp-right"), frame = $("cmp-frame");
    if (!seqs.length) { $("comparer").querySelector(".hint").textContent = "no frame PNGs in this bench run"; return; }
    const fill = (sel, items, value) => {
      sel.innerHTML = "";
      for (const it of items) sel.add(new Option(it, it));
      if (items.includes(value)) sel.value = value;
    };
    fill(seqSel, seqs, seqs[0]);
    function onSequence() {
      const s = R.comparer[seqSel.value];
      const prefer = (name, fallback) => (s.methods.includes(name) ? name : fallback);
      fill(leftSel, s.methods, prefer(leftSel.value || "noisy", s.methods[0]));
      fill(rightSel, s.methods, prefer(rightSel.value || "svgf", s.methods[s.methods.length - 1]));
      frame.max = String(s.frames - 1);
      if (+frame.value > s.frames - 1) frame.value = String(s.frames - 1);
      show();
    }
    function show() {
      const s = R.comparer[seqSel.value], f = pad4(+frame.value);
      $("cmp-img-left").src = `${s.dir}/${leftSel.value}/${f}.png`;
      $("cmp-img-right").src = `${s.dir}/${rightSel.value}/${f}.png`;
      $("cmp-tag-left").textContent = leftSel.value;
      $("cmp-tag-right").textContent = rightSel.value;
      $("cmp-frame-label").textContent = frame.value;
    }
    seqSel.addEventListener("change", onSequence);
    for (const el of [leftSel, rightSel]) el.addEventListener("change", show);
    frame.addEventListener("input", show);
    const view = $("cmp-view");
    let dragging = false;
    const split = (ev) => {
      const r = view.getBoundingClientRect();
      const t = Math.min(1, Math.max(0, (ev.clientX - r.left) / r.width));
      $("cmp-clip").style.width = `${100 * t}%`;
      $("cmp-handle").style.left = `${100 * t}%`;
      view.dataset.split = t.toFixed(3);
    };
    view.addEventListener("dragstart", (ev) => ev.preventDefault());  // a native image drag would cancel the pointer
    view.addEventListener("pointerdown", (ev) => { ev.preventDefault(); dragging = true; view.setPointerCapture(ev.pointerId); split(ev); });
    view.addEventListener("pointermove", (ev) => { if (dragging) split(ev); });
    view.addEventListener("pointerup", () => { dragging = false; });
    onSequence();
  }

  // ---- live SVGF: the exported step, params as graph inputs, one graph per level count ----------------------
  const DTYPE = { float32: Float32Array, float64: Float64Array };

  function b64bytes(s) {
    const bin = atob(s), out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
  }

  function tensorOf(t) {
    const bytes = b64bytes(t.b64);
    return new ort.Tensor(t.dtype, new DTYPE[t.dtype](bytes.buffer), t.shape);
  }

  // rtdenoise.metrics.tonemap: x / (1 + x), then the sRGB transfer curve
  function srgb(y) {
    y = Math.min(1, Math.max(0, y));
    return y <= 0.0031308 ? 12.92 * y : 1.055 * Math.pow(y, 1 / 2.4) - 0.055;
  }
  function tonemap(x) { x = Number.isFinite(x) ? Math.max(0, x) : 0; return srgb(x / (1 + x)); }

  function draw(canvas, data, w, h) {
    canvas.width = w; canvas.height = h;
    const ctx = canvas.getContext("2d"), img = ctx.createImageData(w, h), n = w * h;
    for (let i = 0; i < n; i++) {
      for (let c = 0; c < 3; c++) img.data[4 * i + c] = Math.round(255 * tonemap(data[c * n + i]));
      img.data[4 * i + 3] = 255;
    }
    ctx.putImageData(img, 0, 0);
  }

  async function initLive() {
    const status = (s) => { $("live-status").textContent = s; };
    const L = window.LIVE;
    if (!R.live || !L || !window.ort) { status(R.live_note || "live panel not built"); return; }
    ort.env.logLevel = "error";  // onnxruntime's warnings (e.g. an unknown CPU vendor in wasm) go to console.error
    ort.env.wasm.numThreads = 1;  // threads need cross-origin isolation, which file:// cannot give
    ort.env.wasm.proxy = false;
    ort.env.wasm.wasmBinary = b64bytes(window.ORT_WASM_B64);  // no fetch of the .wasm (blocked on file://)
    ort.env.wasm.wasmPaths = { mjs: URL.createObjectURL(new Blob([window.ORT_GLUE], { type: "text/javascript" })) };
    $("live-about").textContent = `SVGF exported to ONNX (one graph per a-trous level count), ${L.frames.length} frames ` +
      `of ${L.sequence} (${L.width}x${L.height} crop) run as a recurrence in this page with onnxruntime-web ` +
      `${L.ort_version} (wasm, 1 thread) whenever a slider moves.`;
    const frames = L.frames.map((f) => Object.fromEntries(Object.entries(f).map(([k, v]) => [k, tensorOf(v)])));
    draw($("live-noisy"), frames[frames.length - 1].color.data, L.width, L.height);

    const controls = $("live-controls"), values = {};
    const addSlider = (label, min, max, step, value, title) => {
      const wrap = document.createElement("label");
      wrap.title = title;
      wrap.innerHTML = `${label} <input type="range" id="live-${label}" min="${min}" max="${max}" step="${step}" value="${value}"> <output id="live-${label}-value">${value}</output>`;
      controls.appendChild(wrap);
      values[label] = value;
      const input = wrap.querySelector("input");
      input.addEventListener("input", () => { values[label] = +input.value; $(`live-${label}-value`).textContent = input.value; request(); });
    };
    for (const [label, k] of Object.entries(L.knobs)) {
      const [lo, hi] = k.range;
      addSlider(label, lo, hi, (hi - lo) / 200, k.default, `${k.knob}: ${k.doc}`);
    }
    addSlider("levels", Math.min(...L.levels), Math.max(...L.levels), 1, L.default_levels, "a-trous iterations (one exported graph each)");

    const sessions = {};
    const session = async (n) => (sessions[n] ??= ort.InferenceSession.create(b64bytes(L.models[n])));
    const zeros = (spec, w, h) => {
      const shape = spec.shape.map((d) => (d === "B" ? 1 : d === "H" ? h : d === "W" ? w : d));
      const n = shape.reduce((a, b) => a * b, 1);
      return new ort.Tensor(spec.dtype, new DTYPE[spec.dtype](n), shape);
    };

    async function runRecurrence(levels, params) {
      const sess = await session(levels);
      let state = Object.fromEntries(Object.entries(L.state_layout).map(([k, s]) => [k, zeros(s, L.width, L.height)]));
      let out = null;
      for (const f of frames) {
        const feed = { ...f, ...state };
        for (const [k, v] of Object.entries(L.all_knobs)) feed[k] = new ort.Tensor("float32", new Float32Array([v]), []);
        for (const [label, k] of Object.entries(L.knobs)) feed[k.knob] = new ort.Tensor("float32", new Float32Array([params[label]]), []);
        const res = await sess.run(feed);
        state = Object.fromEntries(Object.entries(L.state_map).map(([i, o]) => [i, res[o]]));
        out = res.output;
      }
      return out;
    }

    let busy = false, again = false, runs = 0;
    async function request() {
      if (busy) { again = true; return; }
      busy = true;
      try {
        do {
          again = false;
          const levels = values.levels, params = { ...values };
          const t0 = performance.now();
          const out = await runRecurrence(levels, params);
          const ms = performance.now() - t0;
          draw($("live-out"), out.data, L.width, L.height);
          runs += 1;
          window.LIVE_RESULT = { levels, params, output: Array.from(out.data), runs, ms };
          status(`levels ${levels}, ${Object.entries(L.knobs).map(([l, k]) => `${l} (${k.knob}) ${params[l]}`).join(", ")}: ` +
                 `${frames.length} frames in ${ms.toFixed(0)} ms (${(ms / frames.length).toFixed(0)} ms/frame)`);
        } while (again);
      } catch (e) {
        status(`error: ${e && e.message ? e.message : e}`);
        window.LIVE_RESULT = { error: String(e && e.message ? e.message : e), runs };
        console.error(e);
      } finally {
        busy = false;
      }
    }
    status("running…");
    await request();
  }

  initComparer();
  initLive();
})();
