#pragma once
// Escaping text for HTML and XML (the report page and junit.xml share one rule).
#include <string>
#include <string_view>

namespace ccm::reports {

// Replaces & < > " ' by their entities, so the text is safe in element content and in
// single- or double-quoted attributes of both HTML and XML.
std::string markup_escape(std::string_view text);

}  // namespace ccm::reports
