// What tools/mcap-check and tools/view-check share: a message decoder by schema encoding, as
// Foxglove picks it, and decoded messages as plain JSON.
"use strict";
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const { parse: parseRosmsg } = require("@foxglove/rosmsg");
const { MessageReader: Ros2Reader } = require("@foxglove/rosmsg2-serialization");

// A reader of cdr messages of that schema (omgidl or ros2msg), null for another encoding.
function decoderFor(encoding, name, text) {
  if (encoding === "omgidl") return new MessageReader(name, parseIDL(text));
  if (encoding === "ros2msg") return new Ros2Reader(parseRosmsg(text, { ros2: true }));
  return null;
}

// A decoded message as plain JSON: typed arrays as arrays, 64-bit integers as numbers, NaN and
// infinities as null.
function plain(value) {
  if (typeof value === "bigint") return Number(value);
  if (typeof value === "number") return Number.isFinite(value) ? value : null;
  if (ArrayBuffer.isView(value)) return Array.from(value, plain);
  if (Array.isArray(value)) return value.map(plain);
  if (value && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  }
  return value;
}

module.exports = { decoderFor, plain };
