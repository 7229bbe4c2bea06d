#!/usr/bin/env node
// Connects to a `situated view` server with the reference Foxglove WebSocket client
// (@foxglove/ws-protocol over the `ws` package), subscribes to the topics named, decodes each
// message with the channel's advertised schema, as Foxglove does (omgidl or ros2msg: the
// decoders of ../mcap-check/decode.js) and prints one JSON object on stdout:
//
//   {"server": {"name", "capabilities", "supportedEncodings"},
//    "channels": {TOPIC: {"schema_name", "schema_encoding", "encoding"}},   (every advertised one)
//    "received": {TOPIC: [MESSAGE, ...]},  (decoded, as JSON: 64-bit integers and typed arrays plain)
//    "statuses": [{"level", "message"}, ...],
//    "published": N,                       (goals sent, with --goal)
//    "unadvertised": [TOPIC, ...],         (channels the server took back, in order)
//    "stamps": {TOPIC: [NS, ...]},         (each received message's timestamp, ns)
//    "times": [NS, ...]}                   (the server's time messages, capability "time")
//
// It stops once every topic has --count messages (TOPIC:N: N of that one) and, with
// --until-gone TOPIC, the server has unadvertised that topic's channel, and with --wait-for
// TOPIC:FIELD=VALUE a message of TOPIC (among --topics) has that field; or at --timeout (exit 1). With --goal JSON it
// first advertises TOPIC_OF_GOAL (encoding cdr) and publishes that Goal (the IDL's field names;
// header defaults to zero) --goal-repeat times, --goal-every ms apart, counting as soon as
// the server advertises the goal's channel. --goal-raw HEX sends those bytes instead (a payload
// that is no Goal, which the server must refuse with an error status) and, like --wait-status,
// stops only once a status has come.
//
//   node check.js ws://127.0.0.1:PORT/ --topics /ns/branch_event,/ns/plan [--count 5] [--timeout 30]
//                 [--goal '{"id":7,"active":true,"p":[0.1,0.2],"source":"view","context":[]}' --goal-topic /ns/goal]
"use strict";
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { MessageWriter } = require("@foxglove/omgidl-serialization");
const { parseIDL } = require("@foxglove/omgidl-parser");
// Shared with tools/mcap-check (its node_modules hold the same decoders).
const { decoderFor, plain } = require("../mcap-check/decode");

function parseArgs(argv) {
  const o = { url: null, topics: [], count: 1, timeout: 30, goal: null, goalTopic: null, goalRepeat: 3, goalEvery: 200, goalRaw: null, waitStatus: false, untilGone: null, waitFor: null };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const next = () => {
      if (i + 1 >= argv.length) throw new Error(a + " needs a value");
      return argv[++i];
    };
    if (a === "--topics") o.topics = next().split(",").filter((t) => t);
    else if (a === "--count") o.count = Number(next());
    else if (a === "--timeout") o.timeout = Number(next());
    else if (a === "--goal") o.goal = JSON.parse(next());
    else if (a === "--goal-topic") o.goalTopic = next();
    else if (a === "--goal-raw") o.goalRaw = Uint8Array.from(Buffer.from(next(), "hex"));
    else if (a === "--wait-status") o.waitStatus = true;
    else if (a === "--until-gone") o.untilGone = next();
    else if (a === "--wait-for") {
      const m = /^(.+):([A-Za-z_]+)=(.+)$/.exec(next());
      if (!m) throw new Error("--wait-for TOPIC:FIELD=VALUE");
      o.waitFor = { topic: m[1], field: m[2], value: m[3] };
    }
    else if (a === "--goal-repeat") o.goalRepeat = Number(next());
    else if (a === "--goal-every") o.goalEvery = Number(next());
    else if (!o.url) o.url = a;
    else throw new Error("unexpected argument " + a);
  }
  if (!o.url) throw new Error("usage: node check.js URL --topics T1,T2 [--count N] [--timeout S] [--goal JSON --goal-topic T]");
  if (o.goalRaw) {
    o.goal = o.goal || {};
    o.waitStatus = true;
  }
  if (o.goal && !o.goalTopic) throw new Error("--goal needs --goal-topic");
  return o;
}

function main() {
  let o;
  try {
    o = parseArgs(process.argv.slice(2));
  } catch (e) {
    process.stderr.write("view-check: " + e.message + "\n");
    process.exit(2);
  }
  const out = { server: null, channels: {}, received: {}, statuses: [], published: 0, unadvertised: [], stamps: {},
                times: [] };
  const topicOf = new Map();  // channel id -> topic
  // TOPIC or TOPIC:N (N messages of that topic instead of --count)
  const wanted = new Map();
  for (const t of o.topics) {
    const colon = t.lastIndexOf(":");
    const name = colon > 0 ? t.slice(0, colon) : t;
    wanted.set(name, colon > 0 ? Number(t.slice(colon + 1)) : o.count);
    out.received[name] = [];
    out.stamps[name] = [];
  }
  const readers = new Map();  // subscription id -> {topic, reader}
  const client = new FoxgloveClient({ ws: new WebSocket(o.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  let finished = false;
  const finish = (code, why) => {
    if (finished) return;
    finished = true;
    if (why) process.stderr.write("view-check: " + why + "\n");
    process.stdout.write(JSON.stringify(out) + "\n");
    try {
      client.close();
    } catch (e) {
      // not open: nothing to close
    }
    process.exit(code);
  };
  const done = () =>
    [...wanted].every(([t, n]) => out.received[t].length >= n) &&
    (!o.goal || out.published >= o.goalRepeat) &&
    (!o.waitStatus || out.statuses.length > 0) &&
    (!o.untilGone || out.unadvertised.includes(o.untilGone)) &&
    (!o.waitFor || (out.received[o.waitFor.topic] || []).some((m) => String(m[o.waitFor.field]) === o.waitFor.value));
  const timer = setTimeout(() => finish(1, "timeout after " + o.timeout + " s"), o.timeout * 1000);
  timer.unref();

  client.on("error", (e) => finish(1, "connection error: " + e.message));
  client.on("close", () => finish(done() ? 0 : 1, done() ? null : "connection closed"));
  client.on("serverInfo", (info) => {
    out.server = { name: info.name, capabilities: info.capabilities, supportedEncodings: info.supportedEncodings };
  });
  client.on("status", (s) => {
    out.statuses.push({ level: s.level, message: s.message });
    if (done()) finish(0);
  });
  client.on("unadvertise", (ids) => {
    for (const id of ids) if (topicOf.has(id)) out.unadvertised.push(topicOf.get(id));
    if (done()) finish(0);
  });
  client.on("advertise", (channels) => {
    for (const ch of channels) {
      topicOf.set(ch.id, ch.topic);
      out.channels[ch.topic] = { schema_name: ch.schemaName, schema_encoding: ch.schemaEncoding, encoding: ch.encoding };
      if (wanted.has(ch.topic)) {
        readers.set(client.subscribe(ch.id), { topic: ch.topic, reader: decoderFor(ch.schemaEncoding, ch.schemaName, ch.schema) });
      }
      if (o.goal && ch.topic === o.goalTopic) publishGoal(ch);
    }
  });
  client.on("time", ({ timestamp }) => out.times.push(Number(timestamp)));
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const r = readers.get(subscriptionId);
    if (!r) return;
    out.stamps[r.topic].push(Number(timestamp));
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    out.received[r.topic].push(plain(r.reader.readMessage(bytes)));
    if (done()) finish(0);
  });

  let goalStarted = false;
  function publishGoal(ch) {
    if (goalStarted) return;
    goalStarted = true;
    const writer = new MessageWriter(ch.schemaName, parseIDL(ch.schema));
    const goal = Object.assign({ header: { stamp: { sec: 0, nanosec: 0 }, frame_id: "" } }, o.goal);
    const id = client.advertise({ topic: o.goalTopic, encoding: "cdr", schemaName: ch.schemaName });
    const send = () => {
      client.sendMessage(id, o.goalRaw || writer.writeMessage(goal));
      ++out.published;
      if (out.published < o.goalRepeat) setTimeout(send, o.goalEvery);
      else if (done()) finish(0);
    };
    setTimeout(send, o.goalEvery);
  }
}

main();
