// A Foxglove client from npm (@foxglove/ws-protocol over `ws`): connects, subscribes to every
// advertised channel, decodes the JSON messages and checks each foxglove.SceneUpdate against
// the official JSON Schema (@foxglove/schemas, with ajv). Prints one JSON summary on stdout:
// {channels:[…], topics:{topic:{schemaName, count, last, invalid}}}.
// usage: node foxglove_client.js URL MIN_PER_TOPIC TIMEOUT_S
const { FoxgloveClient } = require('@foxglove/ws-protocol');
const WebSocket = require('ws');
const Ajv = require('ajv');
const path = require('path');

const [url, minCount = '3', timeoutS = '20'] = process.argv.slice(2);
const sceneSchema = require(path.join(path.dirname(require.resolve('@foxglove/schemas/package.json')),
  'schemas/jsonschema/SceneUpdate.json'));
const validateScene = new Ajv({ strict: false, allErrors: false }).compile(sceneSchema);

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const bySub = new Map();
const topics = {};
let channels = [];
const decoder = new TextDecoder();
function finish(code) {
  process.stdout.write(JSON.stringify({ channels, topics }) + '\n');
  client.close();
  process.exit(code);
}
setTimeout(() => finish(3), +timeoutS * 1000);
client.on('error', (e) => { process.stderr.write(`client error: ${e.message}\n`); });
client.on('advertise', (list) => {
  channels = channels.concat(list.map((c) => ({ id: c.id, topic: c.topic, encoding: c.encoding,
    schemaName: c.schemaName, schemaEncoding: c.schemaEncoding, schemaIsJson: isJson(c.schema) })));
  for (const c of list) {
    topics[c.topic] = { schemaName: c.schemaName, count: 0, last: null, invalid: [] };
    bySub.set(client.subscribe(c.id), c);
  }
});
function isJson(s) { try { JSON.parse(s); return true; } catch { return false; } }
client.on('message', ({ subscriptionId, data }) => {
  const c = bySub.get(subscriptionId);
  if (!c) return;
  const msg = JSON.parse(decoder.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)));
  const t = topics[c.topic];
  t.count++;
  t.last = msg;
  if (c.schemaName === 'foxglove.SceneUpdate' && !validateScene(msg) && t.invalid.length < 3) {
    t.invalid.push(JSON.stringify(validateScene.errors).slice(0, 400));
  }
  if (Object.keys(topics).length > 0 && Object.entries(topics).every(([k, x]) => x.count >= (k === '/wire/obstacles' ? 1 : +minCount))) finish(0);
});
