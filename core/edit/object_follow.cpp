// SPDX-License-Identifier: MIT
#include "edit/object_follow.h"

#include <charconv>
#include <string>
#include <string_view>

namespace irt {
namespace {

/// An object of the tree being replayed: who it is (its place in the shape before, or
/// fresh: added by the patch) and its children.
struct Node {
    int id;
    std::vector<Node> children;
};

/// Where an operation's pointer lands in the object tree.
struct Place {
    enum class Kind { Elsewhere, Object, List } kind = Kind::Elsewhere;
    ObjectPath parent;  ///< the list's owner ({}: the top-level objects)
    int index = -1;     ///< an Object's index in that list; -1 for "-" (its end)
};

bool parseIndex(std::string_view token, int* index) {
    if (token.empty() || token.size() > 9)
        return false;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), *index);
    return error == std::errc() && end == token.data() + token.size();
}

/// /objects/i(/children/j)* is an Object, /objects and .../children a List, the rest (an
/// object's keys, other sections) Elsewhere.
Place placeOf(const std::string& pointer) {
    std::vector<std::string_view> tokens;
    const std::string_view p(pointer);
    if (p.empty() || p[0] != '/')
        return {};
    for (std::size_t at = 1;;) {
        const std::size_t slash = p.find('/', at);
        tokens.push_back(p.substr(at, slash == std::string_view::npos ? slash : slash - at));
        if (slash == std::string_view::npos)
            break;
        at = slash + 1;
    }
    if (tokens.empty() || tokens[0] != "objects")
        return {};
    Place place;
    for (std::size_t k = 1; k < tokens.size(); k += 2) {
        int index = 0;
        const bool last = k + 1 == tokens.size();
        if (last && tokens[k] == "-")
            index = -1;
        else if (!parseIndex(tokens[k], &index))
            return {};
        if (last) {
            place.kind = Place::Kind::Object;
            place.index = index;
            return place;
        }
        if (tokens[k + 1] != "children" || index < 0)
            return {};
        place.parent.push_back(index);
    }
    place.kind = Place::Kind::List;
    return place;
}

class Replay {
public:
    explicit Replay(const std::vector<ObjectShape>& shape) {
        ObjectPath path;
        roots_ = fromShape(shape, &path);
    }

    bool apply(const Json& op) {
        const std::string name = op.value("op", "");
        const Place to = placeOf(op.value("path", ""));
        if (name == "move" || name == "copy") {
            const Place from = placeOf(op.value("from", ""));
            if (from.kind == Place::Kind::Elsewhere && to.kind == Place::Kind::Elsewhere)
                return true;
            if (from.kind != Place::Kind::Object || to.kind != Place::Kind::Object)
                return false;  // whole lists moved: not an edit the tree makes
            std::optional<Node> node = take(from, name == "copy");
            if (!node)
                return false;
            const int id = node->id;
            if (!insert(to, std::move(*node)))
                return false;
            if (name == "copy")
                recordAdded(id);
            return true;
        }
        switch (to.kind) {
            case Place::Kind::Elsewhere:
                return true;
            case Place::Kind::List: {
                std::vector<Node>* list = listAt(to.parent);
                if (!list)
                    return false;
                list->clear();
                if (name == "add" || name == "replace") {
                    for (const Json& child : op.value("value", Json::array())) {
                        list->push_back(fresh(child));
                        recordAdded(list->back().id);
                    }
                }
                return true;
            }
            case Place::Kind::Object:
                if (name == "add") {
                    Node node = fresh(op.value("value", Json::object()));
                    const int id = node.id;
                    if (!insert(to, std::move(node)))
                        return false;
                    recordAdded(id);
                    return true;
                }
                if (name == "remove")
                    return take(to, false).has_value();
                if (name == "replace") {  // a new object in its place
                    if (!take(to, false))
                        return false;
                    Node node = fresh(op.value("value", Json::object()));
                    const int id = node.id;
                    insert(to, std::move(node));
                    recordAdded(id);
                }
                return true;  // test: it reads, nothing moves
        }
        return true;
    }

    ObjectFollow result() const {
        ObjectFollow out;
        for (const ObjectPath& p : before_) out.after[p] = std::nullopt;
        std::map<int, ObjectPath> addedAt;
        ObjectPath path;
        walk(roots_, &path, &out, &addedAt);
        for (int id : added_)
            if (auto it = addedAt.find(id); it != addedAt.end())
                out.added.push_back(it->second);
        return out;
    }

private:
    std::vector<Node> fromShape(const std::vector<ObjectShape>& shape, ObjectPath* path) {
        std::vector<Node> out;
        for (std::size_t i = 0; i < shape.size(); ++i) {
            path->push_back(int(i));
            const int id = int(before_.size());
            before_.push_back(*path);
            out.push_back({id, fromShape(shape[i].children, path)});
            path->pop_back();
        }
        return out;
    }

    Node fresh(const Json& object) {
        Node node{nextFresh_++, {}};
        if (object.is_object())
            if (auto it = object.find("children"); it != object.end() && it->is_array())
                for (const Json& child : *it) node.children.push_back(fresh(child));
        return node;
    }

    void recordAdded(int id) { added_.push_back(id); }

    Node* nodeAt(const ObjectPath& path) {
        std::vector<Node>* list = &roots_;
        Node* node = nullptr;
        for (int i : path) {
            if (!list || i < 0 || std::size_t(i) >= list->size())
                return nullptr;
            node = &(*list)[std::size_t(i)];
            list = &node->children;
        }
        return node;
    }

    std::vector<Node>* listAt(const ObjectPath& parent) {
        if (parent.empty())
            return &roots_;
        Node* node = nodeAt(parent);
        return node ? &node->children : nullptr;
    }

    std::optional<Node> take(const Place& at, bool copy) {
        std::vector<Node>* list = listAt(at.parent);
        if (!list || at.index < 0 || std::size_t(at.index) >= list->size())
            return std::nullopt;
        auto it = list->begin() + at.index;
        if (copy)
            return copyOf(*it);
        Node node = std::move(*it);
        list->erase(it);
        return node;
    }

    Node copyOf(const Node& node) {
        Node out{nextFresh_++, {}};
        for (const Node& child : node.children) out.children.push_back(copyOf(child));
        return out;
    }

    bool insert(const Place& at, Node node) {
        std::vector<Node>* list = listAt(at.parent);
        if (!list || at.index > int(list->size()))
            return false;
        list->insert(at.index < 0 ? list->end() : list->begin() + at.index, std::move(node));
        return true;
    }

    void walk(const std::vector<Node>& list, ObjectPath* path, ObjectFollow* out,
              std::map<int, ObjectPath>* addedAt) const {
        for (std::size_t i = 0; i < list.size(); ++i) {
            path->push_back(int(i));
            const int id = list[i].id;
            if (id < int(before_.size()))
                out->after[before_[std::size_t(id)]] = *path;
            else {
                (*addedAt)[id] = *path;
                out->fresh.push_back(*path);
            }
            walk(list[i].children, path, out, addedAt);
            path->pop_back();
        }
    }

    std::vector<Node> roots_;
    std::vector<ObjectPath> before_;  ///< by id: the paths of the objects before the patch
    int nextFresh_ = 1 << 30;
    std::vector<int> added_;
};

}  // namespace

std::vector<ObjectShape> shapeOf(const std::vector<ObjectDesc>& objects) {
    std::vector<ObjectShape> out;
    out.reserve(objects.size());
    for (const ObjectDesc& o : objects) out.push_back({shapeOf(o.children)});
    return out;
}

std::optional<ObjectFollow> followObjects(const std::vector<ObjectShape>& before,
                                          const Json& patch) {
    Replay replay(before);
    if (!patch.is_array())
        return std::nullopt;
    for (const Json& op : patch)
        if (!op.is_object() || !replay.apply(op))
            return std::nullopt;
    return replay.result();
}

ObjectFollow inverted(const ObjectFollow& follow) {
    ObjectFollow out;
    for (const auto& [from, to] : follow.after) {
        if (!to)
            continue;
        out.after[*to] = from;
    }
    for (const ObjectPath& p : follow.fresh) out.after[p] = std::nullopt;
    // Each removed object whose parent stayed is the root of what the undo adds again.
    for (const auto& [from, to] : follow.after) {
        if (to)
            continue;
        ObjectPath parent(from.begin(), from.end() - 1);
        auto up = follow.after.find(parent);
        if (parent.empty() || (up != follow.after.end() && up->second))
            out.added.push_back(from);
    }
    return out;
}

bool movesObjects(const Json& patch) {
    if (!patch.is_array())
        return false;
    for (const Json& op : patch)
        for (const char* key : {"path", "from"})
            if (op.is_object() && op.contains(key) && op[key].is_string() &&
                placeOf(op[key].get<std::string>()).kind != Place::Kind::Elsewhere)
                return true;
    return false;
}

}  // namespace irt
