#!/usr/bin/env node
// Loads the page of `situated view` in headless Chromium (Debian's, through puppeteer-core),
// waits until it shows at least --services services ready and a branch event, then until the
// event count has grown, and keeps a screenshot. Prints one JSON object on stdout:
//
//   {"services": {NAME: STATE}, "events_first": N, "events_later": M, "topics": K,
//    "map_drawn": true|false, "screenshot": FILE, "goal_reply": TEXT}
//
// goal_reply: what the page says after a click in the middle of the map (the server's answer to
// the goal it asks for there).
//
// Exit status 0 when all that was seen within --timeout seconds, 1 otherwise (what was seen is
// printed all the same), 2 on bad arguments.
//   node page.js http://127.0.0.1:PORT/ --screenshot shot.png [--services 3] [--timeout 60]
//                [--chromium /usr/bin/chromium]
"use strict";
const puppeteer = require("puppeteer-core");

function parseArgs(argv) {
  const o = { url: null, screenshot: null, services: 1, timeout: 60, chromium: "/usr/bin/chromium" };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const next = () => {
      if (i + 1 >= argv.length) throw new Error(a + " needs a value");
      return argv[++i];
    };
    if (a === "--screenshot") o.screenshot = next();
    else if (a === "--services") o.services = Number(next());
    else if (a === "--timeout") o.timeout = Number(next());
    else if (a === "--chromium") o.chromium = next();
    else if (!o.url) o.url = a;
    else throw new Error("unexpected argument " + a);
  }
  if (!o.url || !o.screenshot) throw new Error("usage: node page.js URL --screenshot FILE [--services N] [--timeout S]");
  return o;
}

// What the page shows now.
function seen() {
  const services = {};
  for (const tr of document.querySelectorAll("#services tr")) services[tr.dataset.service] = tr.dataset.state;
  const map = document.getElementById("map");
  const px = map.getContext("2d").getImageData(Math.floor(map.width / 2), Math.floor(map.height / 2), 1, 1).data;
  return {
    services,
    events: Number(document.getElementById("events").textContent),
    topics: document.querySelectorAll("#topics tr").length,
    map_drawn: px[3] > 0,
  };
}

async function main() {
  let o;
  try {
    o = parseArgs(process.argv.slice(2));
  } catch (e) {
    process.stderr.write("view-page: " + e.message + "\n");
    process.exit(2);
  }
  const out = { services: {}, events_first: 0, events_later: 0, topics: 0, map_drawn: false, screenshot: o.screenshot,
                goal_reply: "" };
  const browser = await puppeteer.launch({
    executablePath: o.chromium,
    headless: true,
    // Loopback only: every host name but 127.0.0.1 fails to resolve, and no background traffic.
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
           "--disable-background-networking", "--disable-component-update", "--no-first-run"],
  });
  let code = 1;
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 800 });
    await page.goto(o.url, { waitUntil: "load" });
    const until = Date.now() + o.timeout * 1000;
    const poll = async (ok) => {
      for (;;) {
        const s = await page.evaluate(seen);
        if (ok(s) || Date.now() > until) return s;
        await new Promise((r) => setTimeout(r, 200));
      }
    };
    const ready = (s) => Object.values(s.services).filter((v) => v === "ready").length >= o.services;
    const first = await poll((s) => ready(s) && s.events > 0);
    out.events_first = first.events;
    const later = await poll((s) => s.events > first.events);
    Object.assign(out, { services: later.services, events_later: later.events, topics: later.topics, map_drawn: later.map_drawn });
    await page.screenshot({ path: o.screenshot });
    const before = await page.$eval("#goal", (e) => e.textContent);
    await page.click("#map");
    await page.waitForFunction((b) => {
      const t = document.getElementById("goal").textContent;
      return t !== b && !t.endsWith("...");
    }, { timeout: 10000 }, before).catch(() => {});
    out.goal_reply = await page.$eval("#goal", (e) => e.textContent);
    if (ready(later) && out.events_first > 0 && out.events_later > out.events_first) code = 0;
  } finally {
    await browser.close();
  }
  process.stdout.write(JSON.stringify(out) + "\n");
  process.exit(code);
}

main().catch((e) => {
  process.stderr.write("view-page: " + e.stack + "\n");
  process.exit(1);
});
