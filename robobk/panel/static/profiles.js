// RoboBK panel: the person whose meal it is (GET/POST /api/profile), their latest meals, and the
// settings locked while the arm moves.  Plain JS, no build step; reads panel.js's state.
(function () {
  "use strict";
  const $ = (id) => document.getElementById(id);
  const EDITABLE = ["X0", "X9", "X10"];           // robobk/panel/settings.py EDITABLE_IN
  let shown = "";

  function render(p) {
    const sel = $("person-name");
    const names = p.profiles || [];
    const want = ["", ...names].join("\n");
    if (want !== shown) {
      shown = want;
      sel.replaceChildren(new Option("(no profile)", ""), ...names.map((n) => new Option(n, n)));
    }
    sel.value = p.name || "";
    $("person-settings").textContent = p.name
      ? `${p.name}: ` + (Object.entries(p.settings).map(([k, v]) => `${k} ${v}`).join(", ") || "the files' values")
      : "No profile chosen: the meal uses the files' settings.";
    const table = $("meals"), body = table.querySelector("tbody");
    body.replaceChildren(...(p.meals || []).map((m) => {
      const tr = document.createElement("tr");
      for (const text of [m.started, `${m.bites_delivered} of ${m.bites_requested}`,
        `${Math.round(m.duration_s)} s`, String(m.pauses), m.faults.join(", ") || "none"]) {
        const td = document.createElement("td"); td.textContent = text; tr.append(td);
      }
      return tr;
    }));
    table.hidden = !(p.meals || []).length;
  }

  function load() {
    fetch("/api/profile", { credentials: "same-origin" }).then((r) => r.json()).then(render);
  }

  // settings are locked while the arm moves: the values cannot be edited (the server refuses
  // a change there too, and Save says why), and no person can be chosen
  function lock() {
    const st = window.robobkPanel && window.robobkPanel.state;
    const open = Boolean(st) && EDITABLE.includes(st.place) && !st.moving;
    for (const el of document.querySelectorAll("#settings input")) el.readOnly = !open;
    for (const el of document.querySelectorAll("#person-name, #person-use")) el.disabled = !open;
  }

  document.addEventListener("DOMContentLoaded", () => {
    $("person-use").addEventListener("click", () => {
      const name = $("person-name").value;
      if (!name) return;
      fetch("/api/profile", {
        method: "POST", credentials: "same-origin",
        headers: { "Content-Type": "application/json", "X-Robobk-Client": window.robobkPanel.client },
        body: JSON.stringify({ name }),
      }).then((r) => r.json()).then((j) => {
        const msg = $("message-text");
        if (msg) { msg.textContent = j.ok ? `Settings of ${name} in use.` : j.reason; $("message").hidden = false; }
        load();
      });
    });
    load();
    setInterval(lock, 250);
    let last = null;
    setInterval(() => {            // a meal's end adds a row: reload when the arm comes home
      const st = window.robobkPanel && window.robobkPanel.state;
      const place = st ? st.place : null;
      if (place !== last && place === "X0") load();
      last = place;
    }, 500);
  });
})();
