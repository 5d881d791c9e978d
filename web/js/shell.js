// What every page shares: the login check, the header with the account's role and the pages
// that role may use, and small DOM helpers.

import { me, clearToken, can, stop } from './api.js';

export const PAGES = [
  { href: 'rider.html', label: 'Ride', needs: 'viewer' },
  { href: 'live.html', label: 'Live view', needs: 'viewer' },
  { href: 'editor.html', label: 'Map editor', needs: 'viewer' },
];

export function $(sel, root = document) {
  return root.querySelector(sel);
}

export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (v === true) e.setAttribute(k, '');
    else if (v !== false && v != null) e.setAttribute(k, v);
  }
  for (const c of children.flat()) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

// Shows the account in the header, hides what its role cannot do (elements with
// data-needs="rider|operator"), and returns the account. Without a valid token: the login page.
export async function startPage() {
  let account;
  try {
    account = await me();
  } catch (e) {
    document.body.prepend(el('div', { class: 'banner banner-bad' }, `Cannot reach the chair: ${e.message}`));
    throw e;
  }
  if (!account) {
    location.replace(`index.html?next=${encodeURIComponent(location.pathname.slice(1))}`);
    throw new Error('not logged in');
  }
  const header = $('header.top');
  if (header) {
    const here = location.pathname.split('/').pop();
    header.append(
      el('nav', {}, PAGES.filter((p) => can(account.role, p.needs)).map((p) =>
        el('a', { href: p.href, class: p.href === here ? 'current' : '' }, p.label))),
      el('span', { class: 'account', 'data-testid': 'account' },
        `${account.name} · `, el('b', { 'data-testid': 'role' }, account.role)),
      el('button', { class: 'small', onclick: () => { clearToken(); location.href = 'index.html'; } }, 'Log out'),
    );
  }
  document.body.dataset.role = account.role;
  for (const node of document.querySelectorAll('[data-needs]')) {
    if (!can(account.role, node.dataset.needs)) node.hidden = true;
  }
  return account;
}

let toastTimer;
export function toast(message, kind = 'info') {
  let t = $('#toast');
  if (!t) {
    t = el('div', { id: 'toast', role: 'status', 'aria-live': 'polite' });
    document.body.append(t);
  }
  t.textContent = message;
  t.className = `toast toast-${kind}`;
  t.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => { t.hidden = true; }, 6000);
}

// A modal question with big buttons; resolves true or false.
export function confirmDialog(question, yes = 'Yes', no = 'Cancel') {
  return new Promise((resolve) => {
    const dlg = el('dialog', { class: 'confirm', 'data-testid': 'confirm' },
      el('p', {}, question),
      el('div', { class: 'row' },
        el('button', { class: 'big go', value: 'yes', 'data-testid': 'confirm-yes' }, yes),
        el('button', { class: 'big', value: 'no', 'data-testid': 'confirm-no' }, no)));
    dlg.addEventListener('click', (ev) => {
      if (ev.target.tagName === 'BUTTON') dlg.close(ev.target.value);
    });
    dlg.addEventListener('close', () => {
      resolve(dlg.returnValue === 'yes');
      dlg.remove();
    });
    document.body.append(dlg);
    dlg.showModal();
    dlg.querySelector('button.go').focus();
  });
}

// The STOP button of every page: latches the e-stop, retrying until the chair confirms.
export function wireStop(button, where) {
  button.addEventListener('click', () => {
    button.classList.add('pressed');
    stop(`STOP pressed ${where}`, (r) => {
      if (r.ok) button.classList.remove('pressed');
      toast(r.ok ? 'STOP: the chair is stopping.' : `STOP did not reach the chair (try ${r.attempt}); still trying…`, 'bad');
    });
  });
}
