// The page's files (client/web/page/), compiled into the program by client/web/embed.cmake: the
// only files `lcplan web` serves besides its API, so no request can name another file.
//
// Thread-safety: immutable data, shared freely.
#ifndef LCPLAN_CLIENT_WEB_ASSETS_H_
#define LCPLAN_CLIENT_WEB_ASSETS_H_

#include <string_view>
#include <vector>

namespace lcplan::client::web {

struct Asset {
  const char* path;          // the URL path, e.g. "/" or "/app.js"
  const char* content_type;  // e.g. "text/javascript; charset=utf-8"
  std::string_view body;
};

// Every asset, with static storage duration.
const std::vector<Asset>& Assets();

}  // namespace lcplan::client::web

#endif  // LCPLAN_CLIENT_WEB_ASSETS_H_
