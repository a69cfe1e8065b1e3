"""Projects: who sees and changes what. Every study object belongs to one project, and a
user's role in that project (owner, editor or viewer) decides what they may do with it."""
