// The HTTP API of `scanmend serve` (contract: /api/... answers JSON, errors {"error": "..."}).
// Every call goes through request(), which turns an error answer into an ApiError carrying the
// server's one-line message, and counts calls in flight so the page (and its tests) can tell
// when it is idle (body[data-busy]).

export class ApiError extends Error {
  constructor(message, status) {
    super(message);
    this.status = status;
  }
}

let in_flight = 0;
const busy_listeners = [];

export function on_busy_change(listener) { busy_listeners.push(listener); }

/// Runs the async `action` counted as busy from start to end, so that a sequence of requests
/// never looks idle between two of them.
export async function while_busy(action) {
  set_in_flight(+1);
  try {
    return await action();
  } finally {
    set_in_flight(-1);
  }
}

function set_in_flight(delta) {
  in_flight += delta;
  for (const listener of busy_listeners) listener(in_flight > 0);
}

async function error_of(response) {
  let message = `${response.status} ${response.statusText}`;
  try {
    const body = await response.json();
    if (body && typeof body.error === 'string') message = body.error;
  } catch {
    // Not JSON: keep the status line.
  }
  return new ApiError(message, response.status);
}

async function request(method, path, body, as_binary = false) {
  set_in_flight(+1);
  try {
    const init = {method, headers: {}};
    if (body !== undefined) {
      init.headers['Content-Type'] = 'application/json';
      init.body = JSON.stringify(body);
    }
    let response;
    try {
      response = await fetch(path, init);
    } catch (e) {
      throw new ApiError(`the server does not answer (${e.message})`, 0);
    }
    if (!response.ok) throw await error_of(response);
    if (as_binary) return {buffer: await response.arrayBuffer(), headers: response.headers};
    return await response.json();
  } finally {
    set_in_flight(-1);
  }
}

export const api = {
  cloud: () => request('GET', '/api/cloud'),
  points: (budget) => request('GET', `/api/points?budget=${budget}`, undefined, true),
  holes: () => request('GET', '/api/holes'),
  candidates: (id, top = 8) => request('GET', `/api/holes/${id}/candidates?top=${top}`),
  select: (body) => request('POST', '/api/select', body),
  preview: (choice) => request('POST', '/api/preview', choice),
  apply: (choice) => request('POST', '/api/apply', choice),
  undo: () => request('POST', '/api/undo'),
  redo: () => request('POST', '/api/redo'),
  state: () => request('GET', '/api/state'),
  added: () => request('GET', '/api/added'),
  save: () => request('POST', '/api/save'),
  plan: () => request('GET', '/api/plan'),
};
