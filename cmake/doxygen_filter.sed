# Doxygen INPUT_FILTER for dvrdiff's headers, which document with plain // comments:
# the opening comment (up to #pragma once) becomes the file's documentation, a comment line
# before a declaration documents it, and a comment after a member documents that member.
1i //! \\file
1,/^#pragma once/ s@^//\( \|$\)@//!\1@
/^#pragma once/,$ s@^\([[:space:]]*\)//\( \|$\)@\1///\2@
s@^\([[:space:]]*[^/[:space:]].*[;,]\)[[:space:]]*// @\1 ///< @
