// RoboBK panel: live state over a websocket, commands as JSON events.  Plain JS, no build step.
(function () {
  "use strict";
  const $ = (id) => document.getElementById(id);
  // nothing secret stays in the address bar or the history (an old ?token= link)
  if (/[?&]token=/.test(location.search)) history.replaceState(null, "", location.pathname);
  // this screen's id: 128 random bits, a secret it sends only to the server (its credential
  // for the control seat and the heartbeat; the server shows nobody else any client's id)
  const client = Array.from(crypto.getRandomValues(new Uint8Array(16)),
    (b) => b.toString(16).padStart(2, "0")).join("");
  const perf = { firstState: null, latencies: [] };
  window.robobkPanel = { client, perf, state: null, config: null };
  let config = null, state = null, ws = null, beat = null, worker = null, lastClaim = -1e9;
  const buttons = {};

  function post(path, body, method) {
    return fetch(path, {
      method: method || "POST", credentials: "same-origin",
      headers: { "Content-Type": "application/json", "X-Robobk-Client": client },
      body: JSON.stringify(body || {}),
    }).then((r) => r.json().then((j) => ({ status: r.status, body: j })));
  }

  // the net's refusal: shown while it is still true (the server clears it once the place moves on)
  function showRefusal(text) {
    const el = $("refusal");
    if (text) { el.textContent = text; el.hidden = false; } else { el.textContent = ""; el.hidden = true; }
  }

  // this page's own messages: they stay until dismissed or replaced by the next one
  function showMessage(text) {
    $("message-text").textContent = text || "";
    $("message").hidden = !text;
  }

  function press(id, confirmed) {
    if (!state || !config) return;
    const sig = state.controls[id];
    if (!sig) return;
    const body = { signal: sig, control: id };
    if (confirmed) body.confirm = true;
    post("/api/events", body).then((r) => {
      if (r.body.outcome === "refused") showMessage(r.body.reason);
    }).catch(() => showMessage("The robot did not answer: check the connection."));
  }

  function doneEating() {
    post("/api/meal", { action: "done" }).then((r) => {
      if (r.status === 403) showMessage(r.body.reason);
      else if (r.status !== 200) showMessage(r.body.message || "Done eating is not possible now.");
    }).catch(() => showMessage("The robot did not answer: check the connection."));
  }

  function build(cfg) {
    config = cfg;
    window.robobkPanel.config = cfg;
    $("select-key").textContent = cfg.single_switch.select_key;
    const box = $("buttons"), slot = $("stop-slot");
    box.textContent = ""; slot.textContent = "";
    for (const c of cfg.controls) {
      const b = document.createElement("button");
      b.type = "button"; b.textContent = c.name; b.dataset.control = c.id; b.disabled = true;
      if (c.id === cfg.stop_control) { b.className = "stop"; slot.appendChild(b); }
      else box.appendChild(b);
      if (c.caregiver) {      // the caregiver's alone: a dialog asks first, the switch never
        b.classList.add("caregiver");
        b.addEventListener("click", () => askConfirm(c.id));
      } else b.addEventListener("click", () => press(c.id));
      buttons[c.id] = b;
    }
    const d = document.createElement("button");      // ends the meal: the arm moves away, parks
    d.type = "button"; d.textContent = "Done eating"; d.dataset.control = "done"; d.disabled = true;
    d.className = "secondary";
    d.addEventListener("click", doneEating);
    box.appendChild(d);
    buttons.done = d;
    if (scan.on) scan.start();          // turned on (kept from the last visit) before the hello
  }

  // the caregiver's confirmation: only a pointer's click or Enter on "Release the stop"
  // confirms (a Space press, what a person's switch sends, does not)
  let asking = null;
  function askConfirm(id) {
    asking = id;
    const d = $("confirm");
    if (!d.open) d.showModal();
    $("confirm-no").focus();
  }
  function answerConfirm(yes) {
    const id = asking;
    asking = null;
    $("confirm").close();
    if (yes && id) press(id, true);
  }

  function highlight(place) {
    const net = $("net");
    for (const g of net.querySelectorAll("g.node.current")) g.classList.remove("current");
    for (const p of String(place).split(" + ")) {
      const g = document.getElementById("place_" + p);
      if (g) g.classList.add("current");
    }
  }

  function render(st) {
    const first = state === null;
    const fired = state ? state.fired_wall : null;
    state = st; window.robobkPanel.state = st;
    let say = st.screen ? st.screen.say : st.place_words;
    if (st.error) say = "The robot's control stopped: " + st.error + ". It is stopped; restart it.";
    else if (st.halted) say = "The robot stopped itself after a fault; restart it.";
    $("place-code").textContent = st.place;
    $("say").textContent = say;
    $("next").textContent = st.error || st.halted ? "" : (st.screen ? st.screen.next : "");
    // why the arm paused or stopped (a closed screen, the hold button, a check of its own)
    const why = st.screen && st.screen.why ? st.screen.why : "";
    $("why").textContent = why ? "Why: " + why + "." : "";
    $("why").hidden = !why;
    $("bites").textContent = String(st.bites_delivered);
    $("bites-of").textContent = String(st.bites_requested);
    showRefusal(st.refusal ? st.refusal.message : "");
    const mine = st.you ? st.you.controlling : false;
    const held = Boolean(st.controlled);
    $("seat").textContent = mine ? "This screen controls the arm."
      : held ? "View only: another screen controls the arm. You can still Stop."
        : "Nobody controls the arm yet.";
    $("take-control").hidden = mine;
    // nobody in control (free, or its holder went silent): this screen takes the seat
    if (!mine && !held && ws && ws.readyState === WebSocket.OPEN && performance.now() - lastClaim > 1000) {
      lastClaim = performance.now();
      ws.send(JSON.stringify({ type: "claim" }));
    }
    for (const id in buttons) {
      const offered = id === "done" ? Boolean(st.done_eating) : Boolean(st.controls[id]);
      const allowed = id === config.stop_control || mine || !held;
      buttons[id].disabled = !(offered && allowed);
    }
    highlight(st.place);
    const now = Date.now();        // the wall clock, as the server stamps a firing (time.time())
    if (first) {
      perf.firstState = performance.now();
      $("camera").src = "/api/camera.mjpg?t=" + Date.now();  // after the first live state
    }
    if (st.fired_wall && st.fired_wall !== fired) perf.latencies.push(now - st.fired_wall * 1000);
    scan.refresh();
  }

  const proto = location.protocol === "https:" ? "wss:" : "ws:";
  const socketUrl = `${proto}//${location.host}/ws?client=${encodeURIComponent(client)}`;

  // the heartbeat comes from a worker of its own (static/heartbeat.js): a busy main thread
  // must not make this screen look gone; without workers, the page's socket carries it
  function startBeats(periodMs) {
    if (worker) return true;
    if (worker === false) return false;
    try {
      worker = new Worker("/static/heartbeat.js");
      worker.postMessage({ url: socketUrl + "&beat=1", period_ms: periodMs });
      return true;
    } catch (e) {
      worker = false;
      return false;
    }
  }

  function connect() {
    ws = new WebSocket(socketUrl);
    ws.onmessage = (m) => {
      const msg = JSON.parse(m.data);
      if (msg.type === "hello") {
        if (!config) build(msg);
        ws.send(JSON.stringify({ type: "claim" }));
        clearInterval(beat);
        if (!startBeats(msg.heartbeat_ms)) {
          beat = setInterval(() => {
            if (ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify({ type: "heartbeat" }));
          }, msg.heartbeat_ms);
        }
      } else if (msg.type === "state" && config) render(msg);
    };
    ws.onclose = () => {
      clearInterval(beat);
      $("status").textContent = (state ? state.place + " " : "") + "— connection lost, reconnecting…";
      setTimeout(connect, 500);
    };
  }

  // ---- single-switch mode: automatic scanning over the enabled controls
  const scan = {
    on: false, index: -1, timer: null, downAt: null, longTimer: null, chosen: null,
    // the person's switch never reaches a caregiver's control (releasing a stop)
    enabled() {
      return Object.values(buttons).filter((b) => !b.disabled && !b.classList.contains("caregiver"));
    },
    show() {
      for (const b of Object.values(buttons)) b.classList.remove("scan");
      $("scan-now").textContent = "";
      const list = this.enabled();
      if (!this.on || !list.length) return;
      const b = list[this.index % list.length];
      b.classList.add("scan");          // shown, never focused: the keyboard stays where it is
      $("scan-now").textContent = "Highlighted: " + b.textContent;
    },
    step() { this.index += 1; this.show(); },
    refresh() { if (this.on) this.show(); },
    two: false,     // two-switch mode: Space steps the highlight, the select key chooses it
    start() {
      this.on = true; this.index = 0; this.show();
      clearInterval(this.timer);
      if (config && !this.two) this.timer = setInterval(() => this.step(), config.single_switch.scan_s * 1000);
    },
    stop() {
      this.on = false; clearInterval(this.timer);
      for (const b of Object.values(buttons)) b.classList.remove("scan");
    },
  };
  window.robobkPanel.scan = scan;

  // The switch (Space).  A long press is Stop whatever the mode; with scanning on, a short
  // press chooses the highlighted control; with it off, a short press is the browser's own.
  // single-switch mode is this screen's (the person's) choice, kept across reloads
  function setSwitch(on, two) {
    two = Boolean(on && two);
    scan.two = two;
    $("switch-mode").setAttribute("aria-pressed", String(on && !two));
    $("two-switch-mode").setAttribute("aria-pressed", String(two));
    $("switch-help").hidden = !on || two;
    $("two-switch-help").hidden = !two;
    try {
      localStorage.setItem("robobk.singleSwitch", on ? "1" : "0");
      localStorage.setItem("robobk.twoSwitch", two ? "1" : "0");
    } catch (e) { /* private mode */ }
    if (on) scan.start(); else scan.stop();
  }

  // the second switch (two-switch mode): a short press chooses the highlighted control, a
  // long press is Stop (as the first switch's); it never moves the focus
  const sel = { downAt: null, timer: null, fired: false };
  function onSelect(e) {
    if (!config || !scan.on || !scan.two || e.key !== config.single_switch.select_key) return;
    e.preventDefault();
    if (e.type === "keydown") {
      if (e.repeat || sel.downAt !== null) return;
      sel.downAt = performance.now(); sel.fired = false;
      sel.timer = setTimeout(() => {
        sel.timer = null; sel.fired = true; press(config.stop_control);
      }, config.single_switch.long_press_s * 1000);
    } else {
      if (sel.downAt === null) return;
      clearTimeout(sel.timer); sel.timer = null; sel.downAt = null;
      if (sel.fired) return;
      const list = scan.enabled();
      const chosen = list.length ? list[scan.index % list.length].dataset.control : null;
      if (chosen === "done") doneEating(); else if (chosen) press(chosen);
    }
  }

  // with scanning off and nothing focused, three short presses of the switch within
  // TAPS_MS turn scanning on: the person needs no one to do it for them
  const TAPS_MS = 2000;
  const hold = { downAt: null, timer: null, fired: false, taps: [] };
  function onKey(e) {
    if ((e.key !== " " && e.code !== "Space") || !config) return;
    if (e.type === "keydown") {
      if (scan.on) e.preventDefault();
      if (e.repeat || hold.downAt !== null) return;
      hold.downAt = performance.now(); hold.fired = false;
      hold.timer = setTimeout(() => {
        hold.timer = null; hold.fired = true;
        // the release of the switch must not click what has the focus
        if (document.activeElement && document.activeElement.blur) document.activeElement.blur();
        press(config.stop_control);
      }, config.single_switch.long_press_s * 1000);
      if (scan.on && !scan.two) {
        // the highlight holds while the switch is down: the release chooses what was
        // highlighted when the person pressed, even if the scan was due to move on
        clearInterval(scan.timer);
        const list = scan.enabled();
        scan.chosen = list.length ? list[scan.index % list.length].dataset.control : null;
      }
    } else {
      if (hold.downAt === null) return;
      const wasLong = hold.fired;
      clearTimeout(hold.timer); hold.timer = null; hold.downAt = null;
      if (wasLong || scan.on) e.preventDefault();
      const idle = !document.activeElement || document.activeElement === document.body;
      if (!scan.on && !wasLong && idle) {
        e.preventDefault();
        const t = performance.now();
        hold.taps = hold.taps.filter((x) => t - x < TAPS_MS).concat([t]);
        if (hold.taps.length >= 3) { hold.taps = []; setSwitch(true); }
        return;
      }
      if (scan.on && scan.two) {
        if (!wasLong) scan.step();   // the first switch steps; the second one chooses
        return;
      }
      if (scan.on) {
        if (!wasLong && scan.chosen) {
          if (scan.chosen === "done") doneEating(); else press(scan.chosen);
        }
        scan.chosen = null;
        scan.start();               // the scan begins again from the first control
      }
    }
  }

  function loadSettings() {
    fetch("/api/settings", { credentials: "same-origin" }).then((r) => r.json()).then((s) => {
      $("set-bites").value = s.values.bites;
      $("set-speed").value = s.values.approach_speed_mm_s;
      $("set-standoff").value = s.values.stand_off_mm;
      // only a meal whose vision reads pixels has an eye spacing to set
      $("eye-field").hidden = s.values.eye_distance_mm === null;
      if (s.values.eye_distance_mm !== null) $("set-eyes").value = s.values.eye_distance_mm;
      $("settings-limits").textContent = Object.entries(s.limits)
        .map(([k, v]) => `${k}: ${v.why}`).join("; ");
    });
  }

  // the script ends the body: the elements exist; open the socket first (the live state)
  connect();
  document.addEventListener("DOMContentLoaded", () => {
    fetch("/api/net.svg", { credentials: "same-origin" }).then((r) => r.text()).then((svg) => {
      $("net").innerHTML = svg;
      if (state) highlight(state.place);
    });
    const cam = $("camera");
    // the stream plays in the <img> as it comes; refused or ended, it is asked for again
    cam.addEventListener("error", () => setTimeout(() => { cam.src = "/api/camera.mjpg?t=" + Date.now(); }, 1000));
    $("switch-mode").addEventListener("click", () => setSwitch(!(scan.on && !scan.two), false));
    $("two-switch-mode").addEventListener("click", () => setSwitch(!scan.two, true));
    let stored = null, two = null;
    try {
      stored = localStorage.getItem("robobk.singleSwitch");
      two = localStorage.getItem("robobk.twoSwitch");
    } catch (e) { /* private mode */ }
    if (stored === "1") setSwitch(true, two === "1");
    $("message-dismiss").addEventListener("click", () => showMessage(""));
    $("take-control").addEventListener("click", () => post("/api/control", { action: "claim" }).then((r) => {
      if (r.status !== 200) showMessage("Another screen controls the arm and is still connected.");
    }));
    $("settings").addEventListener("submit", (e) => {
      e.preventDefault();
      const body = {
        bites: Number($("set-bites").value),
        approach_speed_mm_s: Number($("set-speed").value),
        stand_off_mm: Number($("set-standoff").value),
      };
      if (!$("eye-field").hidden) body.eye_distance_mm = Number($("set-eyes").value);
      post("/api/settings", body, "PUT").then((r) => {
        showMessage(r.body.ok ? "Settings saved." : r.body.reason);
        if (r.body.ok) loadSettings();
      });
    });
    $("confirm-yes").addEventListener("click", (e) => { if (e.detail > 0) answerConfirm(true); });
    $("confirm-yes").addEventListener("keydown", (e) => {
      if (e.key === "Enter") { e.preventDefault(); answerConfirm(true); }
    });
    $("confirm-no").addEventListener("click", () => answerConfirm(false));
    $("confirm").addEventListener("cancel", () => { asking = null; });
    document.addEventListener("keydown", onKey, true);
    document.addEventListener("keyup", onKey, true);
    document.addEventListener("keydown", onSelect, true);
    document.addEventListener("keyup", onSelect, true);
    loadSettings();
  });
})();

// Pair a phone: the current pairing code's QR code, shown while the box is open and
// fetched again every few seconds (a code works once).  Bound to loopback there are no
// codes (the route answers 404) and the box stays hidden.
(function () {
  const box = document.getElementById("pair"), img = document.getElementById("pair-qr");
  if (!box || !img) return;
  let timer = null;
  const load = () => { img.src = "/api/pair/qr.svg?n=" + Date.now(); };
  fetch("/api/pair/qr.svg", {cache: "no-store"}).then(r => { box.hidden = !r.ok; })
    .catch(() => { box.hidden = true; });
  box.addEventListener("toggle", () => {
    clearInterval(timer);
    if (box.open) { load(); timer = setInterval(load, 5000); }
  });
})();
