// Login: paste a token once; then the pages this role may use.

import { me, setToken, clearToken, can } from './api.js';
import { $, el, PAGES } from './shell.js';

const NOTES = {
  operator: 'Operator: you may edit maps, zones and destinations, approve and activate maps, and drive.',
  rider: 'Rider: you may send the chair to places and stop or resume it. Maps are read-only.',
  viewer: 'Viewer: you may watch, and press STOP. Nothing else can be changed.',
};

async function show(account) {
  $('#login-form').hidden = true;
  $('#signed-in').hidden = false;
  $('#who').textContent = account.name;
  $('#role').textContent = account.role;
  $('#role-note').textContent = NOTES[account.role] || '';
  const nav = $('#pages');
  nav.replaceChildren(...PAGES.filter((p) => can(account.role, p.needs)).map((p) =>
    el('a', { class: 'big-link', href: p.href, 'data-testid': `go-${p.href.replace('.html', '')}` }, p.label)));
  const next = new URLSearchParams(location.search).get('next');
  if (next && /^[a-z]+\.html$/.test(next)) location.replace(next);
}

$('#login-form').addEventListener('submit', async (ev) => {
  ev.preventDefault();
  const err = $('#login-error');
  err.hidden = true;
  setToken($('#token').value);
  try {
    const account = await me();
    if (!account) throw new Error('This token is not valid (or was revoked).');
    await show(account);
  } catch (e) {
    clearToken();
    err.textContent = e.message;
    err.hidden = false;
  }
});

$('#logout').addEventListener('click', () => {
  clearToken();
  location.href = 'index.html';
});

me().then((account) => account && show(account)).catch(() => {});
