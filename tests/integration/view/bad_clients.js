// Misbehaving clients against `ftwire view --foxglove`: an upgrade without the Foxglove
// subprotocol, malformed and unsupported client messages, an oversized message, and a client
// that subscribes and then stops reading (its TCP window fills) while a good Foxglove client
// counts what it still receives. Prints one JSON summary on stdout.
// usage: node bad_clients.js URL MEASURE_S
const { FoxgloveClient } = require('@foxglove/ws-protocol');
const WebSocket = require('ws');

const [url, measureS = '4'] = process.argv.slice(2);
const SUB = FoxgloveClient.SUPPORTED_SUBPROTOCOL;
const out = {};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function noSubprotocol() {
  return new Promise((resolve) => {
    const ws = new WebSocket(url);
    ws.on('unexpected-response', (_req, res) => resolve({ status: res.statusCode }));
    ws.on('open', () => { ws.close(); resolve({ status: 101 }); });
    ws.on('error', (e) => resolve({ error: e.message }));
  });
}

function badMessages() {
  return new Promise((resolve) => {
    const ws = new WebSocket(url, [SUB]);
    const statuses = [];
    const sent = ['this is not json', '{"op":"subscribe","subscriptions":[{"id":1,"channelId":999}]}',
      '{"op":"fly"}', '{"op":"unsubscribe","subscriptionIds":[77]}',
      '{"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]}', '[1,2,3]'];
    ws.on('open', () => {
      for (const m of sent) ws.send(m);
      ws.send(Buffer.from([1, 2, 3, 4]));  // binary: not supported
    });
    ws.on('message', (data, isBinary) => {
      if (isBinary) return;
      const m = JSON.parse(data.toString());
      if (m.op === 'status') statuses.push(m);
      if (statuses.length === sent.length + 1) {
        ws.send('x'.repeat(200 * 1024));  // larger than the server accepts
      }
    });
    ws.on('close', (code) => resolve({ sent: sent.length + 1, statuses, closeCode: code }));
    ws.on('error', () => {});
    setTimeout(() => { ws.terminate(); resolve({ sent: sent.length + 1, statuses, closeCode: 'timeout' }); }, 8000);
  });
}

function stuckClient() {
  // Subscribes to every channel, then stops reading from its socket for good.
  return new Promise((resolve) => {
    const ws = new WebSocket(url, [SUB]);
    ws.on('message', (data, isBinary) => {
      if (isBinary) return;
      const m = JSON.parse(data.toString());
      if (m.op !== 'advertise') return;
      ws.send(JSON.stringify({ op: 'subscribe', subscriptions: m.channels.map((c) => ({ id: c.id, channelId: c.id })) }));
      setTimeout(() => { ws._socket.pause(); resolve(ws); }, 100);
    });
    ws.on('error', () => {});
  });
}

function goodClientRate(seconds) {
  return new Promise((resolve) => {
    const client = new FoxgloveClient({ ws: new WebSocket(url, [SUB]) });
    const subs = new Map();
    let n = 0;
    let t0 = 0;
    client.on('advertise', (list) => {
      for (const c of list) if (c.topic === '/wire/shape') subs.set(client.subscribe(c.id), c);
    });
    client.on('message', ({ subscriptionId }) => {
      if (!subs.has(subscriptionId)) return;
      if (t0 === 0) t0 = Date.now();
      n++;
    });
    client.on('error', () => {});
    setTimeout(() => {
      const dt = (Date.now() - t0) / 1000;
      client.close();
      resolve({ messages: n, seconds: dt, rate: t0 ? n / dt : 0 });
    }, seconds * 1000 + 500);
  });
}

(async () => {
  out.noSubprotocol = await noSubprotocol();
  out.badMessages = await badMessages();
  const stuck = await stuckClient();
  await sleep(1000);  // the stuck client's queue fills
  out.goodClient = await goodClientRate(+measureS);
  out.stuckStillOpen = stuck.readyState === WebSocket.OPEN;
  stuck.terminate();
  process.stdout.write(JSON.stringify(out) + '\n');
  process.exit(0);
})();
