// SPDX-License-Identifier: Apache-2.0
// xdnd_drop: drops one file on a top-level X11 window the way a file manager does, through the
// XDND protocol (version 5, https://www.freedesktop.org/wiki/Specifications/XDND/), so a test
// can drive a window's drop handling (GLFW's drop callback) with no drag source of its own:
// xdotool has no drag and drop.
//
//   xdnd_drop <window name> <file>
//
// <window name> is the window's WM_NAME, exactly or as an ECMAScript regex matching all of it.
// Exit 0 once the window has finished the drop and accepted it; 1 when a step fails or times
// out (each waits at most 10 s), saying which; 2 for bad arguments.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>
#include <thread>

// After the standard headers: X11's macros (None, Status, True) would clash with them.
#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <poll.h>

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kTimeout = std::chrono::seconds(10);
constexpr long kVersion = 5; // the newest XDND version; GLFW 3.3 announces 5 as well

Display* dpy = nullptr;
int last_error = 0;

// A window may vanish while the tree is walked (BadWindow): note it rather than let Xlib's
// default handler end the process.
int on_error(Display*, XErrorEvent* e) {
  last_error = e->error_code;
  return 0;
}

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "xdnd_drop: %s\n", what.c_str());
  std::exit(1);
}

Atom atom(const char* name) { return XInternAtom(dpy, name, False); }

// WM_NAME's bytes: STRING, UTF8_STRING or COMPOUND_TEXT alike, which agree for ASCII titles.
std::optional<std::string> window_name(Window w) {
  XTextProperty text{};
  if (!XGetWMName(dpy, w, &text) || text.value == nullptr) return std::nullopt;
  std::string name;
  if (text.format == 8) name.assign(reinterpret_cast<const char*>(text.value), text.nitems);
  XFree(text.value);
  return name;
}

bool name_matches(const std::string& name, const std::string& pattern) {
  if (name == pattern) return true;
  try {
    return std::regex_match(name, std::regex(pattern));
  } catch (const std::regex_error&) {
    return false; // not a regex: only the exact name counts
  }
}

// Depth first from the root: without a window manager the app's window is a child of the root;
// with one, it sits inside the manager's frame.
Window find_window(Window w, const std::string& pattern) {
  if (const auto name = window_name(w); name && name_matches(*name, pattern)) return w;
  Window root = 0, parent = 0, *children = nullptr;
  unsigned int count = 0;
  if (!XQueryTree(dpy, w, &root, &parent, &children, &count)) return None;
  Window found = None;
  for (unsigned int i = 0; i < count && found == None; ++i) found = find_window(children[i], pattern);
  if (children) XFree(children);
  return found;
}

// The XDND version the window speaks (its XdndAware), or 0 when it takes no drops.
long xdnd_aware(Window w) {
  Atom type = None;
  int format = 0;
  unsigned long items = 0, after = 0;
  unsigned char* data = nullptr;
  long version = 0;
  if (XGetWindowProperty(dpy, w, atom("XdndAware"), 0, 1, False, XA_ATOM, &type, &format, &items, &after, &data) == Success &&
      type == XA_ATOM && format == 32 && items == 1)
    version = static_cast<long>(*reinterpret_cast<Atom*>(data)); // Xlib hands 32-bit items over as longs
  if (data) XFree(data);
  return version;
}

bool viewable(Window w) {
  XWindowAttributes a{};
  return XGetWindowAttributes(dpy, w, &a) && a.map_state == IsViewable;
}

void send(Window target, const char* type, long l0, long l1, long l2, long l3, long l4) {
  XEvent e{};
  e.xclient.type = ClientMessage;
  e.xclient.window = target;
  e.xclient.message_type = atom(type);
  e.xclient.format = 32;
  e.xclient.data.l[0] = l0;
  e.xclient.data.l[1] = l1;
  e.xclient.data.l[2] = l2;
  e.xclient.data.l[3] = l3;
  e.xclient.data.l[4] = l4;
  // No event mask: the event goes to the client that created the window, the app.
  XSendEvent(dpy, target, False, NoEventMask, &e);
  XFlush(dpy);
}

// The next event, or nothing by the deadline.
std::optional<XEvent> next_event(Clock::time_point deadline) {
  while (!XPending(dpy)) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return std::nullopt;
    pollfd fd{ConnectionNumber(dpy), POLLIN, 0};
    poll(&fd, 1, static_cast<int>(left));
  }
  XEvent e;
  XNextEvent(dpy, &e);
  return e;
}

// A file URI (RFC 8089) with every byte outside RFC 3986's unreserved set and '/' escaped;
// GLFW undoes the escapes.
std::string file_uri(const std::filesystem::path& path) {
  std::string uri = "file://";
  for (const unsigned char c : path.string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') uri += static_cast<char>(c);
    else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      uri += hex;
    }
  }
  return uri;
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: xdnd_drop <window name (exact, or a regex matching all of it)> <file>\n");
    return 2;
  }
  const std::string pattern = argv[1];
  const std::string uri = file_uri(std::filesystem::absolute(argv[2]).lexically_normal());
  const std::string uri_list = uri + "\r\n"; // text/uri-list: one URI a line, CRLF ended
  dpy = XOpenDisplay(nullptr);
  if (!dpy) fail("cannot open the display (DISPLAY unset?)");
  XSetErrorHandler(on_error);
  const Window root = DefaultRootWindow(dpy);
  const Atom uri_type = atom("text/uri-list"), selection = atom("XdndSelection"), copy = atom("XdndActionCopy");

  // The window may not exist yet (the app is starting): look again until it is mapped and aware.
  Window target = None;
  long version = 0;
  for (const auto deadline = Clock::now() + kTimeout;;) {
    target = find_window(root, pattern);
    version = target != None && viewable(target) ? xdnd_aware(target) : 0;
    if (version > 0) break;
    if (Clock::now() > deadline) {
      if (target == None) fail("no window named '" + pattern + "' after 10 s");
      fail("window '" + pattern + "' is not mapped or has no XdndAware after 10 s (it takes no drops)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  version = std::min(version, kVersion);
  XSync(dpy, False);
  last_error = 0; // what the walk met (windows gone meanwhile) is no fault of the drop

  // The drag's source: a window of ours, never mapped, that owns XdndSelection (the data) and
  // receives the target's replies.
  const Window source = XCreateSimpleWindow(dpy, root, 0, 0, 1, 1, 0, 0, 0);
  XSetSelectionOwner(dpy, selection, source, CurrentTime);
  if (XGetSelectionOwner(dpy, selection) != source) fail("cannot own XdndSelection");

  // A point inside the window, in root coordinates as XdndPosition carries them.
  XWindowAttributes a{};
  XGetWindowAttributes(dpy, target, &a);
  int x = 0, y = 0;
  Window child = None;
  XTranslateCoordinates(dpy, target, root, a.width / 2, a.height / 2, &x, &y, &child);
  const long src = static_cast<long>(source);

  // XdndEnter: the version in the top byte; one type, so no XdndTypeList (bit 0 clear).
  send(target, "XdndEnter", src, version << 24, static_cast<long>(uri_type), None, None);
  // XdndPosition: the point (x << 16 | y), the time (v1+) and the action asked for (v2+).
  send(target, "XdndPosition", src, 0, (static_cast<long>(x) << 16) | (y & 0xffff), CurrentTime, static_cast<long>(copy));

  const Atom status = atom("XdndStatus"), finished = atom("XdndFinished");
  bool dropped = false, sent_data = false;
  for (const auto deadline = Clock::now() + kTimeout;;) {
    const std::optional<XEvent> e = next_event(deadline);
    if (!e) {
      send(target, "XdndLeave", src, 0, 0, 0, 0); // let the window forget the drag
      fail(!dropped ? "no XdndStatus from the window after 10 s (is its event loop running?)"
           : !sent_data ? "no SelectionRequest for XdndSelection after XdndDrop (10 s)"
                        : "no XdndFinished after the data was sent (10 s)");
    }
    if (e->type == ClientMessage && e->xclient.message_type == status && !dropped) {
      // XdndStatus: bit 0 of l[1] says the window accepts the drop here.
      if (!(e->xclient.data.l[1] & 1)) {
        send(target, "XdndLeave", src, 0, 0, 0, 0);
        fail("the window refused the drop (XdndStatus without accept: not text/uri-list?)");
      }
      // XdndDrop: the time (v1+) is the one the window passes to XConvertSelection.
      send(target, "XdndDrop", src, 0, CurrentTime, 0, 0);
      dropped = true;
    } else if (e->type == SelectionRequest && e->xselectionrequest.selection == selection) {
      // The window converts XdndSelection to text/uri-list: put the URI on its property (8-bit
      // items of the type asked for, which GLFW reads back by that type) and say so.
      const XSelectionRequestEvent& r = e->xselectionrequest;
      XEvent reply{};
      reply.xselection.type = SelectionNotify;
      reply.xselection.requestor = r.requestor;
      reply.xselection.selection = r.selection;
      reply.xselection.target = r.target;
      reply.xselection.time = r.time;
      reply.xselection.property = None; // refused, unless it asks for the one type offered
      if (r.target == uri_type) {
        const Atom property = r.property != None ? r.property : r.target; // ICCCM: None from obsolete clients
        XChangeProperty(dpy, r.requestor, property, uri_type, 8, PropModeReplace,
                        reinterpret_cast<const unsigned char*>(uri_list.data()), static_cast<int>(uri_list.size()));
        reply.xselection.property = property;
        sent_data = true;
      }
      XSendEvent(dpy, r.requestor, False, NoEventMask, &reply);
      XFlush(dpy);
    } else if (e->type == ClientMessage && e->xclient.message_type == finished) {
      // XdndFinished: in v5 bit 0 of l[1] says the window took the data. GLFW (3.3 and since)
      // puts the byte count of what it read there instead, so any non-zero value is taken.
      if (!sent_data) fail("the window finished the drop without asking for the data");
      if (version >= 5 && e->xclient.data.l[1] == 0) fail("the window finished the drop but did not accept it");
      break;
    }
  }
  XSync(dpy, False);
  if (last_error) fail("X error " + std::to_string(last_error) + " during the drop");
  std::printf("xdnd_drop: dropped %s\n", uri.c_str());
  XDestroyWindow(dpy, source);
  XCloseDisplay(dpy);
  return 0;
}
