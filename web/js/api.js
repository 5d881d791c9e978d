// The public REST API and WebSocket of autochaird (see /api/v1/openapi.json), nothing else.

const TOKEN_KEY = 'autochair.token';
const ROLE_RANK = { viewer: 0, rider: 1, operator: 2 };

export function token() {
  return localStorage.getItem(TOKEN_KEY) || '';
}
export function setToken(value) {
  localStorage.setItem(TOKEN_KEY, value.trim());
}
export function clearToken() {
  localStorage.removeItem(TOKEN_KEY);
}

// True when `role` may do what needs `needed` (operator > rider > viewer).
export function can(role, needed) {
  return (ROLE_RANK[role] ?? -1) >= ROLE_RANK[needed];
}

export class ApiError extends Error {
  constructor(status, code, message) {
    super(message);
    this.status = status;
    this.code = code;
  }
}

// One request; JSON in and out. Throws ApiError with the server's {error: {code, message}},
// or code "offline" when the chair cannot be reached.
export async function api(method, path, body, { raw = false, timeoutMs = 15000 } = {}) {
  const headers = { Authorization: `Bearer ${token()}` };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const abort = new AbortController();
  const timer = setTimeout(() => abort.abort(), timeoutMs);
  let res;
  try {
    res = await fetch(path, {
      method,
      headers,
      body: body === undefined ? undefined : JSON.stringify(body),
      signal: abort.signal,
      cache: 'no-store',
    });
  } catch (e) {
    throw new ApiError(0, 'offline', 'The chair cannot be reached.');
  } finally {
    clearTimeout(timer);
  }
  if (!res.ok) {
    let code = `http_${res.status}`;
    let message = res.statusText;
    try {
      const j = await res.json();
      code = j.error.code;
      message = j.error.message;
    } catch (e) {
      // not the JSON error of the design: keep the status line
    }
    throw new ApiError(res.status, code, message);
  }
  if (raw) return res;
  const text = await res.text();
  return text ? JSON.parse(text) : null;
}

// The caller's account ({name, role}), or null without a valid token.
export async function me() {
  if (!token()) return null;
  try {
    return await api('GET', '/api/v1/me');
  } catch (e) {
    if (e.status === 401) return null;
    throw e;
  }
}

// STOP: never gives up. Retries until the server confirms, and reports each try.
export async function stop(reason, onTry = () => {}) {
  for (let attempt = 1; ; attempt++) {
    try {
      await api('POST', '/api/v1/stop', { reason }, { timeoutMs: 3000 });
      onTry({ ok: true, attempt });
      return;
    } catch (e) {
      onTry({ ok: false, attempt, error: e });
      if (e.status && e.status !== 429 && e.status < 500) return;  // refused for good
      await new Promise((r) => setTimeout(r, Math.min(2000, 200 * attempt)));
    }
  }
}

// A binary frame: 4-byte big-endian header length, JSON header, payload (PNG).
export function parseBinaryFrame(buffer) {
  const view = new DataView(buffer);
  const n = view.getUint32(0);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, n)));
  return { header, payload: new Uint8Array(buffer, 4 + n) };
}

// The WebSocket: subscribes to topics, reconnects with backoff, reports the connection.
// handlers: {onMessage(topic, msg), onBinary(topic, header, payload), onConnection(bool)}.
export class Telemetry {
  constructor(topics, handlers, { throttleMs = {} } = {}) {
    this.topics = topics;
    this.handlers = handlers;
    this.throttleMs = throttleMs;
    this.connected = null;  // unknown until the first message or the first failure
    this.started = performance.now();
    this.closed = false;
    this.backoffMs = 250;
    this.lastMessage = 0;
    this.open();
    // A socket that stays silent while "open" is as lost as a closed one (status comes at 10 Hz).
    // One that never got going is lost too.
    this.watchdog = setInterval(() => {
      if (this.connected && performance.now() - this.lastMessage > 3000) this.ws.close();
      if (this.connected === null && performance.now() - this.started > 3000) this.setConnected(false);
    }, 500);
  }

  open() {
    const scheme = location.protocol === 'https:' ? 'wss' : 'ws';
    this.ws = new WebSocket(`${scheme}://${location.host}/api/v1/ws`, [
      'autochair.v1',
      `autochair.token.${token()}`,
    ]);
    this.ws.binaryType = 'arraybuffer';
    this.ws.onopen = () => {
      this.backoffMs = 250;
      this.lastMessage = performance.now();
      const plain = this.topics.filter((t) => !(t in this.throttleMs));
      if (plain.length) this.send({ op: 'subscribe', id: 1, topics: plain });
      for (const [t, ms] of Object.entries(this.throttleMs)) {
        this.send({ op: 'subscribe', id: t, topic: t, msg: { throttle_ms: ms } });
      }
    };
    this.ws.onmessage = (ev) => {
      this.lastMessage = performance.now();
      this.setConnected(true);
      if (typeof ev.data === 'string') {
        const env = JSON.parse(ev.data);
        if (env.op === 'message') this.handlers.onMessage?.(env.topic, env.msg);
        return;
      }
      const { header, payload } = parseBinaryFrame(ev.data);
      this.handlers.onBinary?.(header.topic, header, payload);
    };
    this.ws.onclose = () => {
      this.setConnected(false);
      if (this.closed) return;
      setTimeout(() => this.open(), this.backoffMs);
      this.backoffMs = Math.min(4000, this.backoffMs * 2);
    };
  }

  send(obj) {
    if (this.ws.readyState === WebSocket.OPEN) this.ws.send(JSON.stringify(obj));
  }

  setConnected(value) {
    if (value === this.connected) return;
    this.connected = value;
    this.handlers.onConnection?.(value);
  }

  close() {
    this.closed = true;
    clearInterval(this.watchdog);
    this.ws.close();
  }
}

// Reads a file the API serves behind the token (map images, exports) as a Blob.
export async function fetchBlob(path) {
  const res = await api('GET', path, undefined, { raw: true });
  return res.blob();
}

// Follows a long job (map import) until it ends; resolves with its result.
export async function waitForJob(id, onProgress = () => {}) {
  for (;;) {
    const job = await api('GET', `/api/v1/jobs/${id}`);
    onProgress(job);
    if (job.state === 'done' || job.state === 'succeeded') return job.result;
    if (job.state === 'failed') throw new ApiError(400, job.error?.code || 'job_failed', job.error?.message || job.message || 'the job failed');
    await new Promise((r) => setTimeout(r, 200));
  }
}

// Imports a ROS map_server map (YAML text and image bytes) as a new version of map `name`.
export async function importMap(name, yaml, imageBase64, note, onProgress) {
  const accepted = await api('POST', '/api/v1/maps/import', { name, yaml, image_base64: imageBase64, note });
  return waitForJob(accepted.job, onProgress);
}
