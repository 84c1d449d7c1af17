/* rhtn replay page: draws an episode trace on a canvas, tick by tick, and explains
   every D-discrepancy, refusal and repair from the decision records.

   The trace is data, never code: it is read with JSON.parse from a JSON block, and every
   string from it reaches the page through textContent (or canvas fillText), never HTML.
   The drawing follows rhtn/viz/painter.py, so the page and the PNG pictures agree. */
(function () {
  "use strict";

  function readJson(id) {
    return JSON.parse(document.getElementById(id).textContent);
  }

  const records = readJson("rhtn-trace");
  const view = readJson("rhtn-view");
  const palette = view.palette;
  const goalColors = view.goal_colors;

  // ---- the trace, split by record type (docs/trace-format.md) ----
  let episode = null;
  const ticks = [];
  const decisions = []; // {at, record}: "at" indexes the tick record the decision saw
  let finalMeasures = null;
  for (const record of records) {
    if (record.type === "episode") episode = record;
    else if (record.type === "tick") ticks.push(record);
    else if (record.type === "decision") decisions.push({ at: Math.max(ticks.length - 1, 0), record: record });
    else if (record.type === "measures") finalMeasures = record;
    // Any other type is a world's own record: kept in the trace, not shown.
  }
  // How hazards look, and the world's title, come from the world's registry entry.
  const monsters = view.hazard_drawing === "monster";
  const lastIndex = ticks.length - 1;
  const MOVES = { up: [0, -1], down: [0, 1], left: [-1, 0], right: [1, 0] };

  function agentFor(who) {
    for (const agent of episode.agents) {
      if (agent.id === who || agent.name === who) return agent;
    }
    return null;
  }

  function agentLabel(agent) {
    if (!agent) return "the agent";
    const id = String(agent.id);
    return agent.name && agent.name !== id ? "agent " + id + " (" + agent.name + ")" : "agent " + id;
  }

  function formatArg(value) {
    return value !== null && typeof value === "object" ? JSON.stringify(value) : String(value);
  }

  function formatTask(task) {
    if (!Array.isArray(task) || task.length === 0) return "none";
    return String(task[0]) + "(" + task.slice(1).map(formatArg).join(", ") + ")";
  }

  // One entry per D-discrepancy event, in trace order.
  const entries = [];
  for (const item of decisions) {
    item.record.events.forEach(function (event) {
      entries.push({
        n: entries.length,
        at: item.at,
        decision: item.record,
        event: event,
        agent: agentFor(item.record.agent),
      });
    });
  }

  const state = { index: 0, playing: false, timer: null, selected: null };

  // ---- colours ----
  function hexRgb(hex) {
    let digits = hex.slice(1);
    if (digits.length === 3) digits = digits.split("").map(function (d) { return d + d; }).join("");
    return [0, 2, 4].map(function (k) { return parseInt(digits.slice(k, k + 2), 16); });
  }
  function rgbHex(rgb) {
    return "#" + rgb.map(function (v) { return Math.round(v).toString(16).padStart(2, "0"); }).join("");
  }
  function darker(hex, factor) {
    return rgbHex(hexRgb(hex).map(function (v) { return Math.floor(v * (factor || 0.6)); }));
  }
  function lighter(hex, factor) {
    const f = factor || 0.65;
    return rgbHex(hexRgb(hex).map(function (v) { return Math.floor(v + (255 - v) * f); }));
  }
  function textOn(hex) {
    const c = hexRgb(hex);
    return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2] > 150 ? "#000000" : "#ffffff";
  }
  function agentColor(agent) {
    const goal = agent.goal;
    return Number.isInteger(goal) && goal >= 0 && goal < goalColors.length ? goalColors[goal] : palette.agent_idle;
  }

  // ---- the canvas ----
  const canvas = document.getElementById("map");
  const ctx = canvas.getContext("2d");
  let cell = 24;

  function layout() {
    const room = Math.max(240, Math.min(760, window.innerWidth - 480, window.innerHeight - 230));
    cell = Math.max(10, Math.min(64, Math.floor(room / Math.max(episode.width, episode.height))));
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.round(episode.width * cell * dpr);
    canvas.height = Math.round(episode.height * cell * dpr);
    canvas.style.width = episode.width * cell + "px";
    canvas.style.height = episode.height * cell + "px";
    // The stage is as wide as the map: the controls and legend wrap under it, and the
    // panels stay beside it instead of being pushed below by a one-line legend.
    document.getElementById("stage").style.width = Math.max(episode.width * cell, 440) + "px";
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  }

  function font(px, bold) {
    return (bold ? "600 " : "") + Math.max(7, Math.round(px)) + "px system-ui, sans-serif";
  }

  function text(label, x, y, px, color, align) {
    ctx.font = font(px, true);
    ctx.fillStyle = color;
    ctx.textAlign = align || "center";
    ctx.textBaseline = align ? "top" : "middle";
    ctx.fillText(label, x, y);
  }

  function fillCell(x, y, color, inset) {
    const d = 1 + (inset || 0);
    ctx.fillStyle = color;
    ctx.fillRect(x * cell + d, y * cell + d, cell - 2 * d, cell - 2 * d);
  }

  function drawGrid() {
    const w = episode.width * cell;
    const h = episode.height * cell;
    ctx.fillStyle = palette.background;
    ctx.fillRect(0, 0, w, h);
    ctx.strokeStyle = palette.grid;
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (let x = 0; x <= episode.width; x++) {
      const px = Math.min(x * cell, w - 1) + 0.5;
      ctx.moveTo(px, 0);
      ctx.lineTo(px, h);
    }
    for (let y = 0; y <= episode.height; y++) {
      const py = Math.min(y * cell, h - 1) + 0.5;
      ctx.moveTo(0, py);
      ctx.lineTo(w, py);
    }
    ctx.stroke();
  }

  function hazardCells(hazard) {
    const cells = [];
    const size = hazard.size || 1;
    for (let x = hazard.cell[0]; x < Math.min(hazard.cell[0] + size, episode.width); x++) {
      for (let y = hazard.cell[1]; y < Math.min(hazard.cell[1] + size, episode.height); y++) cells.push([x, y]);
    }
    return cells;
  }

  function drawHazards(tick, covered) {
    const fill = monsters ? palette.monster : palette.zone;
    const edge = monsters ? palette.monster_edge : palette.zone_edge;
    for (const hazard of tick.hazards) {
      const size = hazard.size || 1;
      for (const c of hazardCells(hazard)) {
        // A red zone is a square of red cells (Figure 1); a monster is one creature.
        if (monsters) {
          ctx.fillStyle = fill;
          ctx.fillRect(c[0] * cell, c[1] * cell, cell + 1, cell + 1);
        } else {
          fillCell(c[0], c[1], fill);
        }
        covered.add(c[0] + "," + c[1]);
      }
      ctx.strokeStyle = edge;
      ctx.lineWidth = Math.max(1, Math.floor(cell / 12));
      const right = Math.min(hazard.cell[0] + size, episode.width);
      const bottom = Math.min(hazard.cell[1] + size, episode.height);
      ctx.strokeRect(hazard.cell[0] * cell + 1, hazard.cell[1] * cell + 1,
        (right - hazard.cell[0]) * cell - 2, (bottom - hazard.cell[1]) * cell - 2);
      text(String(hazard.id), hazard.cell[0] * cell + cell / 6, hazard.cell[1] * cell + cell / 8,
        cell / 2 - 2, textOn(fill), "left");
      if (monsters && hazard.hp !== undefined && size > 1) {
        text(hazard.hp + " hp", (hazard.cell[0] + size / 2) * cell, (hazard.cell[1] + size / 2 + 0.35) * cell,
          cell / 2 - 2, textOn(fill));
      }
    }
  }

  function drawGoals(tick, covered) {
    episode.goals.forEach(function (goal, index) {
      let color = goalColors[index];
      const coins = Array.isArray(tick.gold) ? tick.gold[index] : undefined;
      if (coins === 0) color = lighter(color);
      const inset = covered.has(goal.cell[0] + "," + goal.cell[1]) ? Math.max(2, Math.floor(cell / 5)) : 0;
      fillCell(goal.cell[0], goal.cell[1], color, inset);
      ctx.strokeStyle = darker(color, 0.75);
      ctx.lineWidth = 1;
      const d = 1.5 + inset;
      ctx.strokeRect(goal.cell[0] * cell + d, goal.cell[1] * cell + d, cell - 2 * d, cell - 2 * d);
      if (coins !== undefined) {
        text(String(coins), (goal.cell[0] + 0.5) * cell, (goal.cell[1] + 0.5) * cell, cell / 2, textOn(color));
      }
    });
  }

  function pathsUpTo(index) {
    const paths = new Map();
    for (let i = 0; i <= index; i++) {
      for (const agent of ticks[i].agents) {
        if (!paths.has(agent.id)) paths.set(agent.id, []);
        const cells = paths.get(agent.id);
        const last = cells[cells.length - 1];
        if (!last || last[0] !== agent.cell[0] || last[1] !== agent.cell[1]) cells.push(agent.cell);
      }
    }
    return paths;
  }

  function drawPaths(tick, index) {
    const paths = pathsUpTo(index);
    const colors = new Map(tick.agents.map(function (a) { return [a.id, agentColor(a)]; }));
    const ids = Array.from(paths.keys());
    const spread = Math.max(1, Math.floor(cell / 10));
    ctx.lineWidth = Math.max(2, Math.floor(cell / 8));
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    ids.forEach(function (id, k) {
      const cells = paths.get(id);
      if (cells.length < 2) return;
      const shift = (k - (ids.length - 1) / 2) * spread;
      ctx.strokeStyle = darker(colors.get(id) || palette.agent_idle);
      ctx.beginPath();
      cells.forEach(function (c, i) {
        const x = c[0] * cell + cell / 2 + shift;
        const y = c[1] * cell + cell / 2 + shift;
        if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      });
      ctx.stroke();
    });
  }

  function onStart(agent) {
    return agent.cell[0] === episode.start[0] && agent.cell[1] === episode.start[1];
  }

  // A zone that respawned over the start shows around it: the start is drawn inset.
  function drawStart(tick, covered) {
    const count = tick.agents.filter(onStart).length;
    const under = covered.has(episode.start[0] + "," + episode.start[1]);
    fillCell(episode.start[0], episode.start[1], palette.start, under ? Math.max(2, Math.floor(cell / 6)) : 0);
    text(count ? count + "s" : "s", (episode.start[0] + 0.5) * cell, (episode.start[1] + 0.5) * cell,
      cell / 2 - (under ? 2 : 0), palette.start_text);
  }

  // Where each agent's disc is drawn: {x, y, r} in pixels; agents on the start cell are
  // counted by its "5s" label instead, as in the paper's Figure 1.
  function discs(tick) {
    const byCell = new Map();
    for (const agent of tick.agents) {
      if (onStart(agent)) continue;
      const key = agent.cell[0] + "," + agent.cell[1];
      if (!byCell.has(key)) byCell.set(key, []);
      byCell.get(key).push(agent);
    }
    // As the painter does: several agents on one cell are the disc of the lowest id,
    // full size, and a badge with their count.
    const placed = new Map();
    byCell.forEach(function (group) {
      const first = group.reduce(function (a, b) { return String(b.id) < String(a.id) ? b : a; });
      placed.set(first.id, {
        x: first.cell[0] * cell + cell / 2,
        y: first.cell[1] * cell + cell / 2,
        r: Math.max(1, cell / 2 - Math.max(1.5, cell / 12)),
        count: group.length,
        at: first.cell,
      });
    });
    return placed;
  }

  function drawAgents(tick, placed) {
    for (const agent of tick.agents) {
      const disc = placed.get(agent.id);
      if (!disc) continue;
      drawDisc(agent, disc);
      if (disc.count > 1) drawBadge(disc.count, disc.at);
    }
  }

  // The count of agents sharing a cell, in its top-right corner (painter.py's _badge).
  function drawBadge(count, at) {
    const r = Math.max(4, cell * 0.22);
    const x = (at[0] + 1) * cell - r;
    const y = at[1] * cell + r;
    ctx.beginPath();
    ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.fillStyle = palette.badge;
    ctx.fill();
    ctx.lineWidth = 1;
    ctx.strokeStyle = palette.background;
    ctx.stroke();
    text(String(count), x, y, r * 1.4, palette.badge_text);
  }

  function drawDisc(agent, disc) {
    const color = agentColor(agent);
    ctx.beginPath();
    ctx.arc(disc.x, disc.y, disc.r, 0, 2 * Math.PI);
    ctx.fillStyle = color;
    ctx.fill();
    ctx.lineWidth = Math.max(1, Math.round(cell / 16));
    ctx.strokeStyle = palette.agent_edge;
    ctx.stroke();
    text(String(agent.id), disc.x, disc.y, disc.r * 1.2, textOn(color));
    if (agent.status === "dead") {
      const r = disc.r * 0.8;
      ctx.beginPath();
      ctx.moveTo(disc.x - r, disc.y - r);
      ctx.lineTo(disc.x + r, disc.y + r);
      ctx.moveTo(disc.x + r, disc.y - r);
      ctx.lineTo(disc.x - r, disc.y + r);
      ctx.lineWidth = Math.max(2, cell / 10);
      ctx.stroke();
    }
  }

  // A move drawn from the agent's disc (x, y, r) towards the centre of the cell next to
  // ``from`` that ``move`` leads to: the move taken is a solid arrow; a refused move is
  // a dashed line ending in a cross on the cell it would have entered.
  function arrow(from, disc, move, color, refused) {
    const delta = MOVES[move];
    if (!delta) return; // a move the page cannot draw (e.g. "stay"): the panel names it
    const x1 = (from[0] + delta[0] + 0.5) * cell;
    const y1 = (from[1] + delta[1] + 0.5) * cell;
    const angle = Math.atan2(y1 - disc.y, x1 - disc.x);
    const cos = Math.cos(angle);
    const sin = Math.sin(angle);
    const clear = disc.r + Math.max(3, cell / 7) + 3; // past the selection ring
    const x0 = disc.x + cos * clear;
    const y0 = disc.y + sin * clear;
    const head = Math.max(6, cell * 0.28);
    const cross = Math.max(4, cell * 0.15);
    const end = refused ? cross * 1.3 : head * 0.6; // where the shaft stops short of (x1, y1)
    const width = Math.max(2.5, cell / 7);
    function shaft() {
      ctx.beginPath();
      ctx.moveTo(x0, y0);
      ctx.lineTo(x1 - cos * end, y1 - sin * end);
    }
    function tip() {
      ctx.beginPath();
      if (refused) {
        ctx.moveTo(x1 - cross, y1 - cross); ctx.lineTo(x1 + cross, y1 + cross);
        ctx.moveTo(x1 + cross, y1 - cross); ctx.lineTo(x1 - cross, y1 + cross);
      } else {
        ctx.moveTo(x1, y1);
        ctx.lineTo(x1 - head * Math.cos(angle - 0.45), y1 - head * Math.sin(angle - 0.45));
        ctx.lineTo(x1 - head * Math.cos(angle + 0.45), y1 - head * Math.sin(angle + 0.45));
        ctx.closePath();
      }
    }
    ctx.save();
    ctx.lineCap = "round";
    ctx.lineJoin = "round";
    // A white casing first: a refused move usually points into a red zone, red on red.
    ctx.strokeStyle = "#ffffff";
    ctx.lineWidth = width + 4;
    shaft();
    ctx.stroke();
    tip();
    ctx.stroke();
    ctx.strokeStyle = color;
    ctx.fillStyle = color;
    ctx.lineWidth = width;
    if (refused) ctx.setLineDash([cell / 6, cell / 9]);
    shaft();
    ctx.stroke();
    ctx.setLineDash([]);
    tip();
    if (refused) ctx.stroke(); else ctx.fill();
    ctx.restore();
  }

  function ring(x, y, r) {
    ctx.save();
    ctx.lineWidth = Math.max(3, cell / 7);
    ctx.strokeStyle = palette.agent_edge;
    ctx.beginPath();
    ctx.arc(x, y, r + ctx.lineWidth / 2 + 1, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.lineWidth = Math.max(2, cell / 10);
    ctx.strokeStyle = palette.highlight;
    ctx.stroke();
    ctx.restore();
  }

  function witnessCells(witness, tick) {
    if (Array.isArray(witness) && witness.length === 2 && witness.every(Number.isInteger)) return [witness];
    const id = witness !== null && typeof witness === "object" && "id" in witness ? witness.id : witness;
    for (const hazard of tick.hazards) {
      if (hazard.id === id || String(hazard.id) === String(id)) return hazardCells(hazard);
    }
    return [];
  }

  // The slider index an event is shown at: the tick its decision produced (tick N),
  // one after the tick record the agent decided on (entry.at, tick N-1).
  function shownAt(entry) {
    return Math.min(entry.at + 1, lastIndex);
  }

  function agentDisc(tick, agentId) {
    const me = tick.agents.find(function (a) { return a.id === agentId; });
    if (!me) return null;
    return { agent: me, x: (me.cell[0] + 0.5) * cell, y: (me.cell[1] + 0.5) * cell, r: cell / 2 - Math.max(1.5, cell / 12) };
  }

  function drawHighlight(tick) {
    const entry = state.selected;
    if (!entry) return;
    const shown = state.index === shownAt(entry);
    // At the event's tick, the zone and the moves are those of the state the agent decided on.
    const seen = shown ? ticks[entry.at] : tick;
    // The directive's zone (or monster): its witness names it.
    const cells = witnessCells(entry.event.witness, seen);
    if (cells.length) {
      const xs = cells.map(function (c) { return c[0]; });
      const ys = cells.map(function (c) { return c[1]; });
      const x = Math.min.apply(null, xs) * cell;
      const y = Math.min.apply(null, ys) * cell;
      const w = (Math.max.apply(null, xs) + 1) * cell - x;
      const h = (Math.max.apply(null, ys) + 1) * cell - y;
      ctx.save();
      ctx.lineWidth = Math.max(3, cell / 6);
      ctx.strokeStyle = palette.highlight;
      ctx.strokeRect(x - 1, y - 1, w + 2, h + 2);
      ctx.lineWidth = 1.5;
      ctx.strokeStyle = palette.agent_edge;
      ctx.setLineDash([4, 3]);
      ctx.strokeRect(x - 3, y - 3, w + 6, h + 6);
      ctx.restore();
    }
    if (!entry.agent) return;
    const disc = agentDisc(tick, entry.agent.id);
    if (!disc) return;
    // The agent is lifted: drawn full size at its cell's centre, over any agents that
    // share the cell (and over the start's label), so its ring and moves can be seen.
    drawDisc(disc.agent, disc);
    if (shown) {
      const from = agentDisc(seen, entry.agent.id) || disc;
      const event = entry.event;
      if (wentAhead(event)) {
        // The repair kept the move (a soft directive broken on purpose, or trouble seen
        // further ahead), a user overrode the directive, or the policy ignores
        // directives (Compliant): the move was taken.
        arrow(from.agent.cell, from, event.action[0], palette.chosen, false);
      } else {
        arrow(from.agent.cell, from, event.action[0], palette.rejected, true);
      }
      if (event.replacement && event.replacement[0] === "stay") waitMark(from, MOVES[event.action[0]]);
      else if (event.replacement) arrow(from.agent.cell, from, event.replacement[0], palette.chosen, false);
      if (from !== disc && (from.x !== disc.x || from.y !== disc.y)) ring(from.x, from.y, from.r);
    }
    ring(disc.x, disc.y, disc.r);
  }

  // A wait (the move taken is "stay"): a pause sign in the move-taken colour beside the
  // disc, on the side away from the refused move (``away``, its delta) so the two never meet.
  function waitMark(disc, away) {
    const h = Math.max(7, disc.r * 1.15);
    const w = Math.max(2, h / 3.5);
    const span = w * 2.8;
    const gap = disc.r + Math.max(3, cell / 7) + 4;
    const d = away || [1, 0];
    let x = disc.x - d[0] * (gap + span / 2) - span / 2;
    let y = disc.y - d[1] * (gap + h / 2) - h / 2;
    x = Math.max(1, Math.min(x, episode.width * cell - span - 1));
    y = Math.max(1, Math.min(y, episode.height * cell - h - 1));
    ctx.save();
    ctx.fillStyle = palette.chosen;
    ctx.fillRect(x, y, w, h);
    ctx.fillRect(x + w * 1.8, y, w, h);
    ctx.restore();
  }

  function wentAhead(event) {
    return event.response === "unchanged" || event.response === "overridden" || event.response === "ignored";
  }

  // An abandonment that stops the agent for good (boxed in, or only hard directives left):
  // the decision record's event says so with "stop": true.
  function stops(event) {
    return event.response === "abandoned" && event.stop === true;
  }

  function responseLabel(event) {
    return stops(event) ? "stopped" : event.response;
  }

  function draw() {
    const tick = ticks[state.index];
    const covered = new Set();
    drawGrid();
    drawHazards(tick, covered);
    drawGoals(tick, covered);
    drawPaths(tick, state.index);
    drawStart(tick, covered);
    const placed = discs(tick);
    drawAgents(tick, placed);
    drawHighlight(tick);
  }

  // ---- the panels (text only: every trace string goes through textContent) ----
  function el(tag, content, className) {
    const node = document.createElement(tag);
    if (content !== undefined && content !== null) node.textContent = String(content);
    if (className) node.className = className;
    return node;
  }

  function swatch(color) {
    const node = el("span", null, "swatch");
    node.style.background = color;
    return node;
  }

  function goalLabel(index) {
    if (!Number.isInteger(index) || index < 0 || index >= episode.goals.length) return el("span", "none");
    const node = el("span");
    node.appendChild(swatch(goalColors[index]));
    node.appendChild(document.createTextNode(String(episode.goals[index].name)));
    return node;
  }

  function buildHeader() {
    const domain = view.title || String(episode.domain);
    const title = domain + " · " + episode.agent + " agent";
    document.getElementById("title").textContent = title;
    document.title = "rhtn replay: " + title + ", seed " + episode.seed;
    const parts = [
      "p = " + episode.p,
      "seed " + episode.seed,
      episode.width + " × " + episode.height,
      episode.agents.length + (episode.agents.length === 1 ? " agent" : " agents"),
      ticks[lastIndex].tick + " ticks",
    ];
    if (typeof episode.config_hash === "string") parts.push("config " + episode.config_hash.slice(0, 12));
    document.getElementById("subtitle").textContent = parts.join(" · ");
    document.getElementById("agents-points").textContent = monsters ? "hp" : "energy";
  }

  function buildLegend() {
    const legend = document.getElementById("legend");
    function item(color, label) {
      const li = el("li");
      li.appendChild(swatch(color));
      li.appendChild(document.createTextNode(label));
      legend.appendChild(li);
    }
    item(monsters ? palette.monster : palette.zone, String(episode.hazard_kind) + (monsters ? " (id, hp)" : " (id)"));
    item(palette.start, "start (agents on it)");
    episode.goals.forEach(function (goal, i) {
      item(goalColors[i], String(goal.name) + (monsters ? " gold" : ""));
    });
    item(palette.rejected, "refused move");
    item(palette.chosen, "move taken instead");
  }

  function buildEvents() {
    const list = document.getElementById("events");
    document.getElementById("event-count").textContent = "(" + entries.length + ")";
    document.getElementById("no-events").hidden = entries.length > 0;
    for (const entry of entries) {
      const li = el("li");
      li.dataset.n = String(entry.n);
      const button = el("button");
      button.type = "button";
      const head = el("span", null, "event-head");
      head.appendChild(el("b", "tick " + tickOf(entry)));
      head.appendChild(document.createTextNode(" · " + agentLabel(entry.agent) + " · " + entry.event.kind));
      head.appendChild(el("span", responseLabel(entry.event), "tag " + responseLabel(entry.event)));
      button.appendChild(head);
      button.appendChild(el("span", entry.decision.sentence, "event-sentence"));
      button.addEventListener("click", function () { select(entry); });
      li.appendChild(button);
      list.appendChild(li);
      entry.item = li;
    }
  }

  function tickOf(entry) {
    return Number.isInteger(entry.decision.tick) ? entry.decision.tick : ticks[entry.at].tick;
  }

  function measureKeys() {
    const keys = [];
    function add(obj) {
      for (const key of Object.keys(obj)) if (keys.indexOf(key) < 0) keys.push(key);
    }
    for (const tick of ticks) add(tick.measures);
    if (finalMeasures) {
      // The final record also names the episode (domain, agent, p, seed): not measures.
      for (const key of Object.keys(finalMeasures)) {
        if (typeof finalMeasures[key] === "number" && key !== "p" && key !== "seed" && keys.indexOf(key) < 0) keys.push(key);
      }
    }
    return keys;
  }
  const measureNames = measureKeys();

  function show(value) {
    if (value === undefined) return "";
    if (typeof value === "number" && !Number.isInteger(value)) return String(Math.round(value * 1000) / 1000);
    return value !== null && typeof value === "object" ? JSON.stringify(value) : String(value);
  }

  function updateMeasures(tick) {
    const body = document.querySelector("#measures tbody");
    body.replaceChildren();
    for (const key of measureNames) {
      const row = el("tr");
      row.appendChild(el("td", key));
      row.appendChild(el("td", show(tick.measures[key])));
      row.appendChild(el("td", finalMeasures ? show(finalMeasures[key]) : ""));
      body.appendChild(row);
    }
  }

  function updateAgents(tick) {
    const body = document.querySelector("#agents tbody");
    body.replaceChildren();
    for (const agent of tick.agents) {
      const known = agentFor(agent.id);
      const row = el("tr");
      row.dataset.agent = String(agent.id);
      if (state.selected && state.selected.agent && state.selected.agent.id === agent.id) row.className = "selected";
      row.appendChild(el("td", agent.id));
      row.appendChild(el("td", known ? known.name : ""));
      row.appendChild(el("td", agent.status));
      row.appendChild(el("td", "(" + agent.cell[0] + ", " + agent.cell[1] + ")", "cell"));
      const goal = el("td");
      goal.appendChild(goalLabel(agent.goal));
      row.appendChild(goal);
      row.appendChild(el("td", show(monsters ? agent.hp : agent.energy)));
      body.appendChild(row);
    }
  }

  function updateEventMarks() {
    for (const entry of entries) {
      const classes = [];
      if (shownAt(entry) === state.index) classes.push("now");
      if (state.selected === entry) classes.push("selected");
      entry.item.className = classes.join(" ");
    }
  }

  function updateNote() {
    const note = document.getElementById("view-note");
    const entry = state.selected;
    if (entry && shownAt(entry) === state.index) {
      const event = entry.event;
      let how = "the refused move is the red dashed line ending in a cross, the move taken the green arrow";
      if (wentAhead(event)) how = "the green arrow is the move it went ahead with";
      if (event.replacement && event.replacement[0] === "stay") how = "the refused move is the red dashed line ending in a cross; the green pause sign: it waits";
      else if (stops(event)) how = "the refused move is the red dashed line ending in a cross; no safe way on was left, so it stopped";
      note.textContent = "The map shows tick " + tickOf(entry) + "; the moves start from the cell "
        + agentLabel(entry.agent) + " decided in, on the state of the tick before: " + how + ".";
      note.hidden = false;
    } else {
      note.hidden = true;
    }
  }

  function explain(entry) {
    const textNode = document.getElementById("explain-text");
    const details = document.getElementById("explain-details");
    details.replaceChildren();
    if (!entry) {
      textNode.textContent = "Click an event below to see it on the map.";
      textNode.className = "muted";
      details.hidden = true;
      return;
    }
    textNode.textContent = entry.decision.sentence;
    textNode.className = "";
    const event = entry.event;
    function row(term, value, className) {
      if (value === undefined || value === null || value === "") return;
      details.appendChild(el("dt", term));
      details.appendChild(el("dd", value, className));
    }
    row("tick", String(tickOf(entry)));
    row("agent", agentLabel(entry.agent));
    row("directive", event.directive);
    row("witness", show(event.witness));
    row("D-discrepancy", event.kind + ": " + event.violation);
    if (Number.isInteger(event.depth) && event.depth > 1) { // an agent that looks ahead
      row("ahead", event.depth + " actions ahead" + (event.trigger ? ", at " + formatTask(event.trigger) : ""));
    }
    if (wentAhead(event)) row("went ahead with", formatTask(event.action), "move-chosen");
    else row("refused", formatTask(event.action), "move-rejected");
    row("response", responseLabel(event));
    if (event.replacement) {
      const waits = event.replacement[0] === "stay";
      row("taken instead", formatTask(event.replacement) + (waits ? ": it waits" : ""), "move-chosen");
    }
    row("note", event.note);
    row("overridden by", event.overridden_by);
    details.hidden = false;
  }

  // ---- control ----
  const slider = document.getElementById("slider");
  const playButton = document.getElementById("play");
  const tickLabel = document.getElementById("tick-label");
  const speed = document.getElementById("speed");

  function setIndex(index) {
    state.index = Math.max(0, Math.min(lastIndex, index));
    slider.value = String(state.index);
    tickLabel.textContent = "tick " + ticks[state.index].tick + " / " + ticks[lastIndex].tick;
    canvas.dataset.tick = String(ticks[state.index].tick);
    const tick = ticks[state.index];
    draw();
    updateMeasures(tick);
    updateAgents(tick);
    updateEventMarks();
    updateNote();
  }

  function select(entry) {
    pause();
    state.selected = entry;
    explain(entry);
    setIndex(entry ? shownAt(entry) : state.index);
    if (entry) showInList(entry.item);
  }

  // Scroll the events list (only the list, never the page) so that ``item`` is visible.
  function showInList(item) {
    const list = document.getElementById("events");
    const top = item.offsetTop - list.offsetTop;
    if (top < list.scrollTop) list.scrollTop = top;
    else if (top + item.offsetHeight > list.scrollTop + list.clientHeight) {
      list.scrollTop = top + item.offsetHeight - list.clientHeight;
    }
  }

  function pause() {
    if (state.timer !== null) window.clearInterval(state.timer);
    state.timer = null;
    state.playing = false;
    playButton.textContent = "Play";
    playButton.setAttribute("aria-pressed", "false");
  }

  function play() {
    if (state.index >= lastIndex) setIndex(0);
    state.playing = true;
    playButton.textContent = "Pause";
    playButton.setAttribute("aria-pressed", "true");
    state.timer = window.setInterval(function () {
      if (state.index >= lastIndex) pause();
      else setIndex(state.index + 1);
    }, 1000 / Number(speed.value));
  }

  function togglePlay() {
    if (state.playing) pause(); else play();
  }

  function step(by) {
    pause();
    setIndex(state.index + by);
  }

  playButton.addEventListener("click", togglePlay);
  document.getElementById("back").addEventListener("click", function () { step(-1); });
  document.getElementById("forward").addEventListener("click", function () { step(1); });
  slider.addEventListener("input", function () { pause(); setIndex(Number(slider.value)); });
  speed.addEventListener("change", function () { if (state.playing) { pause(); play(); } });

  document.addEventListener("keydown", function (ev) {
    if (ev.altKey || ev.ctrlKey || ev.metaKey) return;
    if (ev.target && ev.target.tagName === "SELECT") return; // the speed menu uses the arrows
    if (ev.key === " ") togglePlay();
    else if (ev.key === "ArrowRight") step(1);
    else if (ev.key === "ArrowLeft") step(-1);
    else if (ev.key === "Home") step(-lastIndex - 1);
    else if (ev.key === "End") step(lastIndex + 1);
    else if (ev.key === "Escape") select(null);
    else return;
    // Handled here, so a focused button or the slider must not act on the key as well.
    ev.preventDefault();
  });
  document.addEventListener("keyup", function (ev) {
    if (ev.key === " ") ev.preventDefault(); // a focused button would click on key-up
  });
  window.addEventListener("resize", function () { layout(); draw(); });

  slider.max = String(lastIndex);
  buildHeader();
  buildLegend();
  buildEvents();
  layout();
  setIndex(0);

  // A small read-only view of the page's state, for tests and the curious console user.
  window.rhtnReplay = Object.freeze({
    index: function () { return state.index; },
    tick: function () { return ticks[state.index].tick; },
    count: ticks.length,
    cellPx: function () { return cell; },
    playing: function () { return state.playing; },
    selected: function () { return state.selected ? state.selected.n : null; },
    agentCells: function () {
      const cells = {};
      for (const agent of ticks[state.index].agents) cells[String(agent.id)] = agent.cell.slice();
      return cells;
    },
  });
})();
